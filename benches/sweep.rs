//! The placement sweep's scaling: the welder's spiral (201 samples, all eight
//! configurations) at 64 base placements, on a rayon pool of 1 and of 2 threads. Criterion
//! reports cells per second; the ratio of the two is the speed-up. (At 16 placements the
//! cells' unequal costs left one worker idle at the end of every sweep: 1.38× on the quiet
//! host on 2026-12-21, while 64 placements split evenly.)
//!
//! Beside it, in the same run and on the same pools, the host's ceiling: 64 tasks of pure
//! register arithmetic (no memory traffic, no allocation, no sharing; each about half as
//! long as a cell). Its 2-thread ratio is what "linear" can mean on this host at the time: under
//! load, Linux shares the CPUs between sessions (autogroup), not threads, so a second thread
//! gains only as much CPU as the other sessions leave idle. The sweep's speed-up over the ceiling's is
//! the sweep's own efficiency.
//!
//! Last, not timed: the workers' CPU time over repeated sweeps on 1 and on 2 threads
//! (`/proc/thread-self/schedstat`, Linux), printed with how evenly the cells divided on 2 —
//! the speed-up two free CPUs would give, whatever the load.
//!
//! `cargo bench --bench sweep`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kidym::compare::Options;
use kidym::compare::sweep::{Grid, Sweep, sweep_model};
use kidym::runtime::motion::ToolMotion;
use rayon::prelude::*;
use std::hint::black_box;
use std::sync::atomic::AtomicBool;

kidym::model!("models/welder.toml");

/// Register-only arithmetic: `steps` rounds over 24 independent chains (enough to fill
/// the floating-point pipes, so a hyperthread sibling would not add throughput).
fn spin(seed: u64, steps: u64) -> f64 {
    let mut x: [f64; 24] = core::array::from_fn(|i| seed as f64 * 1e-3 + i as f64);
    for _ in 0..steps {
        for v in &mut x {
            *v = *v * 0.999_999_9 + 1e-9;
        }
    }
    x.iter().sum()
}

/// Rounds of [`spin`] per task: about half a cell's time.
const SPIN_STEPS: u64 = 60_000;

fn grid() -> Grid {
    Grid::parse("x=-0.1:0.1:8,y=-0.1:0.1:4,yaw=-0.2:0.2:2").expect("the grid")
}

fn options() -> Options {
    Options {
        samples: 201,
        ..Options::default()
    }
}

fn run(grid: &Grid, options: &Options, motion: &(impl ToolMotion + Sync)) -> Sweep {
    sweep_model(
        &welder::Model,
        black_box(motion),
        grid,
        options,
        |_| {},
        &AtomicBool::new(false),
    )
}

fn scaling(c: &mut Criterion) {
    let (grid, options) = (grid(), options());
    let motion = welder::motion("spiral").expect("the spiral");
    let mut group = c.benchmark_group("welder_spiral_sweep_64_cells");
    group.throughput(Throughput::Elements(grid.len() as u64));
    group.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        group.bench_function(format!("sweep_{threads}_threads"), |b| {
            b.iter(|| pool.install(|| run(&grid, &options, &motion)))
        });
        group.bench_function(format!("ceiling_{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    (0..grid.len() as u64)
                        .into_par_iter()
                        .map(|i| spin(black_box(i), SPIN_STEPS))
                        .sum::<f64>()
                })
            })
        });
    }
    group.finish();
    balance(&grid, &options, &motion);
}

/// This thread's time on a CPU so far, ns (Linux), if known.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Each worker's CPU time over 50 sweeps on a pool of `threads`, ms; `None` without
/// `/proc/thread-self/schedstat`.
fn worker_cpu(
    threads: usize,
    grid: &Grid,
    options: &Options,
    motion: &(impl ToolMotion + Sync),
) -> Option<Vec<f64>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let before: Vec<u64> = pool
        .broadcast(|_| cpu_ns())
        .into_iter()
        .collect::<Option<_>>()?;
    for _ in 0..50 {
        pool.install(|| run(grid, options, motion));
    }
    let after = pool.broadcast(|_| cpu_ns().unwrap_or(0));
    Some(
        after
            .iter()
            .zip(&before)
            .map(|(a, b)| a.saturating_sub(*b) as f64 * 1e-6)
            .collect(),
    )
}

/// The CPU time of 50 sweeps on 1 thread and on 2, and the speed-up the 2-thread split
/// allows (the total over the busiest worker's).
fn balance(grid: &Grid, options: &Options, motion: &(impl ToolMotion + Sync)) {
    let (Some(one), Some(two)) = (
        worker_cpu(1, grid, options, motion),
        worker_cpu(2, grid, options, motion),
    ) else {
        println!("sweep balance: no /proc/thread-self/schedstat here");
        return;
    };
    let total: f64 = two.iter().sum();
    let busiest = two.iter().copied().fold(0.0, f64::max);
    println!(
        "sweep balance, 50 sweeps: CPU time {:.1} ms on 1 thread; {:.1} ms + {:.1} ms = {total:.1} ms on 2, which split {:.3}x (the speed-up on two free CPUs)",
        one[0],
        two[0],
        two[1],
        total / busiest
    );
}

criterion_group!(benches, scaling);
criterion_main!(benches);
