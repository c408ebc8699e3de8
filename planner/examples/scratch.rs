use caging_planner::input::{builtin, Shape};
use caging_planner::plan::{plan, PlanParams};
use caging_planner::Vec2;
fn main() {
    let shape = builtin::rectangle();
    let base = plan(&shape, &PlanParams::default()).unwrap();
    let (s, c) = (0.7f64.sin(), 0.7f64.cos());
    let pts: Vec<Vec2> = shape.outer_polygon(96).into_iter().map(|p| Vec2::new(c * p.x - s * p.y + 3.0, s * p.x + c * p.y - 1.5)).collect();
    let moved = Shape::polygon("m", "m", pts).unwrap();
    let r = plan(&moved, &PlanParams::default()).unwrap();
    for rep in [&base, &r] {
        let p = rep.plan().unwrap();
        println!("{:?} b={} s={:.17} tau={}", p.fingers.iter().map(|f| f.pivot).collect::<Vec<_>>(), p.margin, p.scatter, p.tau);
        println!("{:?}", rep.convexified.hull.core);
    }
    // parry check
    use parry2d::math::{Vector, Pose};
    let a: Vec<Vector> = vec![Vector::new(0.,0.),Vector::new(1.,0.),Vector::new(1.,1.),Vector::new(0.,1.)];
    let pa = parry2d::shape::ConvexPolygon::from_convex_hull(&a).unwrap();
    let b: Vec<Vector> = a.iter().map(|p| *p + Vector::new(0.3, 0.1)).collect();
    let pb = parry2d::shape::ConvexPolygon::from_convex_hull(&b).unwrap();
    let id = Pose::identity();
    println!("{:?}", parry2d::query::contact(&id, &pa, &id, &pb, 10.0));
    println!("{:?}", parry2d::query::contact(&id, &pa, &Pose::from_translation(Vector::new(0.3,0.1)), &pa, 10.0));
}
