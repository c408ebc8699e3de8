//! PCD reader: the three encodings give the same frame; bad headers and short data are typed
//! errors that list the problems.

use super::*;

const HEADER: &str = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n\
                      COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\n";

/// Six points of a 3×2 cloud; point 4 is NaN (no reading), point 5 has z < 0 (invalid).
fn cloud() -> Vec<([f32; 3], u32)> {
    vec![
        ([0.0, 0.0, 1.0], 0x00FF_0000),
        ([0.1, 0.0, 1.0], 0x0000_FF00),
        ([0.2, 0.0, 1.5], 0x0000_00FF),
        ([0.0, 0.1, 2.0], 0x0012_3456),
        ([f32::NAN, f32::NAN, f32::NAN], 0),
        ([0.2, 0.1, -1.0], 0),
    ]
}

fn binary(compressed: bool) -> Vec<u8> {
    let pts = cloud();
    let kind = if compressed {
        "binary_compressed"
    } else {
        "binary"
    };
    let mut out = format!("{HEADER}DATA {kind}\n").into_bytes();
    let mut raw = Vec::new();
    if compressed {
        for f in 0..4 {
            for (p, c) in &pts {
                let v = if f < 3 {
                    p[f].to_le_bytes()
                } else {
                    c.to_le_bytes()
                };
                raw.extend_from_slice(&v);
            }
        }
        let packed = lzf::compress(&raw).unwrap();
        out.extend_from_slice(&(packed.len() as u32).to_le_bytes());
        out.extend_from_slice(&(raw.len() as u32).to_le_bytes());
        out.extend_from_slice(&packed);
    } else {
        for (p, c) in &pts {
            for v in p {
                out.extend_from_slice(&v.to_le_bytes());
            }
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    out
}

fn ascii() -> Vec<u8> {
    let mut s = format!("{HEADER}DATA ascii\n");
    for (p, c) in cloud() {
        s += &format!("{} {} {} {c}\n", p[0], p[1], p[2]);
    }
    s.into_bytes()
}

fn check(frame: &DepthFrame) {
    assert_eq!((frame.width(), frame.height()), (3, 2));
    assert_eq!(frame.valid_count(), 4);
    assert_eq!(frame.point(2, 0).unwrap().z, 1.5);
    assert!((frame.point(0, 1).unwrap().y - 0.1).abs() < 1e-7);
    assert!(frame.point(1, 1).is_none() && frame.point(2, 1).is_none());
    let rgb = frame.rgb().unwrap();
    assert_eq!(rgb[0], [255, 0, 0]);
    assert_eq!(rgb[2], [0, 0, 255]);
    assert_eq!(rgb[3], [0x12, 0x34, 0x56]);
}

#[test]
fn ascii_binary_and_compressed_decode_the_same_cloud() {
    let o = Path::new("c.pcd");
    let a = parse_pcd(o, &ascii()).unwrap();
    let b = parse_pcd(o, &binary(false)).unwrap();
    let c = parse_pcd(o, &binary(true)).unwrap();
    check(&a);
    check(&b);
    check(&c);
    assert_eq!(b, c);
    assert_eq!(a.points(), b.points());
}

#[test]
fn short_data_is_truncated() {
    let o = Path::new("t.pcd");
    for bytes in [binary(false), binary(true), ascii()] {
        let cut = &bytes[..bytes.len() - 10];
        let e = parse_pcd(o, cut).unwrap_err();
        assert!(
            matches!(e, InputError::Truncated { .. })
                || matches!(e, InputError::CorruptData { .. }),
            "{e}"
        );
        assert!(e.to_string().starts_with("t.pcd: "), "{e}");
    }
    let e = parse_pcd(o, &binary(false)[..HEADER.len() + 12 + 40]).unwrap_err();
    assert!(
        matches!(
            e,
            InputError::Truncated {
                expected: 96,
                found: 40,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn inconsistent_headers_list_every_problem() {
    let o = Path::new("h.pcd");
    let text = HEADER
        .replace("SIZE 4 4 4 4", "SIZE 4 4 4")
        .replace("POINTS 6", "POINTS 7")
        + "DATA binary\n";
    let e = parse_pcd(o, text.as_bytes()).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, InputError::PcdHeader { .. }), "{m}");
    assert!(m.contains("SIZE has 3 entries for 4 fields"), "{m}");
    assert!(m.contains("POINTS 7 ≠ WIDTH × HEIGHT = 6"), "{m}");

    let cases = [
        (HEADER.to_string(), "no DATA line"),
        (
            HEADER.replace("FIELDS x y z rgb", "FIELDS a y z rgb") + "DATA ascii\n",
            "no field `x`",
        ),
        (
            HEADER
                .replace("HEIGHT 2", "HEIGHT 1")
                .replace("POINTS 6", "POINTS 3")
                + "DATA ascii\n",
            "unorganised",
        ),
        (HEADER.to_string() + "DATA lzma\n", "unknown DATA kind"),
        (
            HEADER.replace("TYPE F F F U", "TYPE F F F Q") + "DATA ascii\n",
            "TYPE `Q`",
        ),
        (
            HEADER.replace("VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 1") + "DATA ascii\n",
            "VIEWPOINT needs 7 numbers",
        ),
        (
            HEADER.replace("SIZE 4 4 4 4", "SIZE 2 4 4 4") + "DATA ascii\n",
            "float must be 4 or 8",
        ),
    ];
    for (text, want) in cases {
        let e = parse_pcd(o, text.as_bytes()).unwrap_err();
        assert!(e.to_string().contains(want), "want `{want}` in `{e}`");
    }
}

#[test]
fn a_wrong_uncompressed_size_or_corrupt_lzf_is_an_error() {
    let o = Path::new("z.pcd");
    let mut b = binary(true);
    let at = b.len() - (b.len() - HEADER.len() - "DATA binary_compressed\n".len()) + 4;
    b[at] = b[at].wrapping_add(1);
    assert!(matches!(
        parse_pcd(o, &b).unwrap_err(),
        InputError::PcdHeader { .. }
    ));
    let mut b = binary(true);
    let n = b.len();
    b[n - 3] = 0xFF; // a back-reference far before the start
    b[n - 2] = 0xFF;
    assert!(parse_pcd(o, &b).is_err());
}
