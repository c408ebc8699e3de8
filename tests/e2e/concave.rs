//! A concave plan's recording: `concave/pockets` and `concave/researched` (DESIGN §5) read
//! back and compared with the plan.

use super::*;

#[test]
fn a_concave_recording_holds_its_pockets_and_researched_fingers() {
    // The U (DejaVu Sans Bold): one pocket, its notch; the 4-finger plan moves one finger into
    // it (planner/tests/concave.rs checks the geometry).
    let dir = TempDir::new("concave_rrd");
    let file = dir.join("u.rrd");
    let shape =
        caging_planner::input::load_shape(&workspace_root().join("assets/concave/dejavu_U.json"))
            .unwrap();
    let mut rec = RrdRecorder::create(&file, "caging").unwrap();
    let report = plan_with_recorder(&shape, &PlanParams::default(), &mut rec).unwrap();
    rec.finish().unwrap();
    let c = report.concave.as_ref().expect("concave stage");
    let p = report.plan().expect("plan");
    let r = Recording::read(&file).unwrap();
    let pockets = r.only("concave/pockets");
    let strips = pockets.strips();
    assert_eq!(strips.len(), c.pockets.len());
    for (s, pk) in strips.iter().zip(&c.pockets) {
        assert_eq!(s.len(), pk.boundary.len() + 1, "closed by its bridge");
        assert_eq!(s[0], s[s.len() - 1]);
    }
    let researched = r.only("concave/researched").positions();
    let expected: Vec<[f32; 2]> = p
        .fingers
        .iter()
        .filter(|f| f.researched)
        .map(|f| [f.position.x as f32, f.position.y as f32])
        .collect();
    assert!(!expected.is_empty());
    assert_eq!(researched, expected);
    // `concave/candidates`: every candidate of the re-searched fingers' pockets, the chosen
    // ones (the re-searched fingers) among them in the re-searched colour.
    let chosen = c.chosen().expect("a re-search");
    let count: usize = chosen
        .movable
        .iter()
        .map(|&k| c.candidates[chosen.fingers[k].pocket.unwrap()].len())
        .sum();
    let row = r.only("concave/candidates");
    let candidates = row.positions();
    assert_eq!(candidates.len(), count);
    let colors = row.colors("Points2D:colors");
    for p in &expected {
        let i = candidates
            .iter()
            .position(|q| q == p)
            .expect("a re-searched finger is one of the candidates");
        assert_eq!(
            colors[i],
            [255, 0, 200, 255],
            "the chosen candidate's colour"
        );
    }
}
