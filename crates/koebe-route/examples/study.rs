use koebe_route::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(2000);
    let r: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let field = Field::rectangle(
        [0.0, 0.0],
        [30.0, 20.0],
        vec![
            vec![
                [8.0, 5.0],
                [14.0, 5.0],
                [14.0, 15.0],
                [12.0, 15.0],
                [12.0, 7.0],
                [8.0, 7.0],
            ],
            vec![[19.0, 8.0], [25.0, 6.0], [24.0, 14.0], [22.0, 10.0]],
        ],
    )
    .unwrap();
    let opts = StudyOptions {
        nodes: n,
        radius: r,
        pairs: 2000,
        deployment: Deployment::PerturbedGrid { jitter: 0.4 },
        ..Default::default()
    };
    match simulate(&field, &opts) {
        Ok(s) => println!("{}", serde_json::to_string_pretty(&s.report(1)).unwrap()),
        Err(e) => println!("error: {e}"),
    }
}
