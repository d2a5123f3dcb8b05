mod common;
use common::Rng;
kidym::model!("models/puma560.toml");
kidym::model!("models/welder.toml");

fn pose_err(a: &kidym::runtime::Pose<f64>, b: &kidym::runtime::Pose<f64>) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (a.position[i] - b.position[i]).abs())
        .fold(0.0, f64::max);
    let ra = a.rotation();
    let rb = b.rotation();
    let dr = (0..9)
        .map(|k| (ra[k / 3][k % 3] - rb[k / 3][k % 3]).abs())
        .fold(0.0, f64::max);
    (dp, dr)
}

#[test]
fn quick() {
    let mut rng = Rng::new(3);
    let mut worst = (0.0f64, 0.0f64);
    let mut fails = 0;
    for _ in 0..2000 {
        let q: [f64; 6] = std::array::from_fn(|_| rng.range(-3.0, 3.0));
        let pose = puma560::forward_kinematics(&q);
        let sols = puma560::ik_all(&pose, &[0.0; 6]);
        for (k, s) in sols.iter().enumerate() {
            match s {
                Ok(sq) => {
                    let p = puma560::forward_kinematics(sq);
                    let (a, b) = pose_err(&p, &pose);
                    worst = (worst.0.max(a), worst.1.max(b));
                    if a > 1e-9 || b > 1e-9 {
                        fails += 1;
                        if fails < 5 {
                            eprintln!(
                                "cfg {} q {:?} sol {:?} err {a} {b}",
                                puma560::CONFIGURATIONS[k],
                                q,
                                sq
                            );
                        }
                    }
                }
                Err(e) => {
                    fails += 1;
                    if fails < 5 {
                        eprintln!("cfg {} err {e}", puma560::CONFIGURATIONS[k]);
                    }
                }
            }
        }
    }
    eprintln!("puma worst {worst:?} fails {fails}");
    let mut worst = (0.0f64, 0.0f64);
    let mut fails = 0;
    for _ in 0..2000 {
        let q: [f64; 6] = std::array::from_fn(|_| rng.range(-3.0, 3.0));
        let pose = welder::forward_kinematics(&q);
        let sols = welder::ik_all(&pose, &[0.0; 6]);
        for s in sols.iter() {
            match s {
                Ok(sq) => {
                    let p = welder::forward_kinematics(sq);
                    let (a, b) = pose_err(&p, &pose);
                    worst = (worst.0.max(a), worst.1.max(b));
                    if a > 1e-9 || b > 1e-9 {
                        fails += 1;
                    }
                }
                Err(_) => {
                    fails += 1;
                }
            }
        }
    }
    eprintln!("welder worst {worst:?} fails {fails}");
}

#[test]
fn rtb() {
    let fk: Vec<Vec<f64>> = csv::Reader::from_path("tests/data/puma560_rtb_fkine.csv")
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(|c| c.parse().unwrap()).collect())
        .collect();
    let mut rdr = csv::Reader::from_path("tests/data/puma560_rtb_ikine_a.csv").unwrap();
    let mut worst = 0.0f64;
    let mut bad = 0;
    for r in rdr.records() {
        let r = r.unwrap();
        let pose_i: usize = r[0].parse().unwrap();
        let cfg = &r[1];
        let want: Vec<f64> = (2..8).map(|i| r[i].parse().unwrap()).collect();
        let row = &fk[pose_i];
        let pose = kidym::runtime::Pose {
            position: [row[6], row[7], row[8]],
            orientation: [row[18], row[19], row[20], row[21]],
        };
        let k = puma560::CONFIGURATIONS
            .iter()
            .position(|c| *c == cfg)
            .unwrap();
        let got = puma560::ik_all(&pose, &[0.0; 6])[k].unwrap();
        let d = (0..6)
            .map(|i| {
                let x = (got[i] - want[i]).rem_euclid(2.0 * std::f64::consts::PI);
                x.min(2.0 * std::f64::consts::PI - x)
            })
            .fold(0.0, f64::max);
        if d > 1e-6 {
            bad += 1;
            if bad < 6 {
                eprintln!("{pose_i} {cfg}: got {got:?} want {want:?}");
            }
        }
        worst = worst.max(d);
    }
    eprintln!("rtb worst {worst:e} bad {bad}");
}
