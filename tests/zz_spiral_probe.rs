use kidym::runtime::motion::ToolMotion;
kidym::model!("models/welder.toml");
#[test]
fn probe() {
    let m = welder::motion("spiral").unwrap();
    let mut hints = [[0.0; 6]; 8];
    let mut lo = [[f64::INFINITY; 6]; 8];
    let mut hi = [[f64::NEG_INFINITY; 6]; 8];
    let mut err = vec![String::new(); 8];
    for k in 0..=400 {
        let t = 4.0 * k as f64 / 400.0;
        let pose = m.pose(t).unwrap();
        let sols = welder::ik_all(&pose, &hints);
        for (c, s) in sols.iter().enumerate() {
            match s {
                Ok(q) => { for i in 0..6 { lo[c][i] = lo[c][i].min(q[i]); hi[c][i] = hi[c][i].max(q[i]); } hints[c] = *q; }
                Err(e) => if err[c].is_empty() { err[c] = format!("{e} at t={t}"); },
            }
        }
    }
    for c in 0..8 {
        let r: Vec<String> = (0..6).map(|i| format!("[{:.0},{:.0}]", lo[c][i].to_degrees(), hi[c][i].to_degrees())).collect();
        eprintln!("{:16} {} {}", welder::CONFIGURATIONS[c], r.join(" "), err[c]);
    }
}
