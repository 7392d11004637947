mod common;
use selvedge_cloth::{Iterations, Run, Scene};

#[test]
#[ignore]
fn smoke() {
    let g = common::gpu();
    let name = std::env::var("SCENE").unwrap_or("drape".into());
    let frames: u32 = std::env::var("FRAMES").ok().and_then(|f| f.parse().ok()).unwrap_or(20);
    let scene = Scene::new(&name, 2244, 1).unwrap();
    let mut run = Run::new(&g.device, &g.queue, g.pipelines.clone(), scene, Iterations::default(), false).unwrap();
    for _ in 0..frames {
        let s = pollster::block_on(run.frame(&g.device, &g.queue)).unwrap();
        println!("{}", s.csv_row());
    }
}
