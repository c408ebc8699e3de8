//! `caging plan MESH --dim 3` as a process (issue 12): bad meshes exit 2 with one stderr line
//! naming the file and no file left behind; a good mesh plans (exit 0, or 3 without a cage).

use crate::TempDir;
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_caging"))
        .args(args)
        .output()
        .expect("spawn caging");
    (
        out.status.code().expect("exited normally"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_meshes_exit_2_as_a_process() {
    let dir = TempDir::new("plan3d-process");
    let cases: [(&str, &[u8], &str); 4] = [
        (
            "flat.obj",
            b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
            "no volume",
        ),
        (
            "three.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "fewer than 4",
        ),
        (
            "nan.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv nan 0 0\nf 1 2 3\nf 1 4 5\n",
            "NaN",
        ),
        (
            "cut.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2",
            "truncated",
        ),
    ];
    let save = dir.join("out.rrd");
    for (name, bytes, problem) in cases {
        let file = dir.join(name);
        std::fs::write(&file, bytes).unwrap();
        let f = file.to_str().unwrap();
        let (code, out, err) = run(&["plan", f, "--json", "--save", save.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(out.is_empty(), "{name}: no output: {out}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{name}: one line: {err}");
        assert!(
            lines[0].contains(f) && lines[0].contains(problem),
            "{name}: {err}"
        );
        std::fs::remove_file(&file).unwrap();
        assert!(
            dir.files().is_empty(),
            "{name}: nothing left: {:?}",
            dir.files()
        );
    }
    let (code, out, err) = run(&["plan", "box", "--pivots", "100"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("margin b"), "{out}");
}
