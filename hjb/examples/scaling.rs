//! The scaling table of Lukes synthesis: median wall time of `synthesise` for seeded random
//! systems with `m = 2` over `n ∈ {2, 4, 6, 8}` and degree `k ∈ {2, …, 6}`, printed as a
//! Markdown table. Run with `cargo run --release -p pamkit-hjb --example scaling`.

use pamkit_hjb::synthesise;
use std::time::Instant;

#[path = "../benches/common/random_system.rs"]
mod random_system;

fn main() {
    let degrees = [2u32, 3, 4, 5, 6];
    println!(
        "| n \\ degree | {} |",
        degrees.map(|d| d.to_string()).join(" | ")
    );
    println!("|---|{}", "---|".repeat(degrees.len()));
    for n in [2usize, 4, 6, 8] {
        let sys = random_system::random_system(n, 2, 1);
        let cells: Vec<String> = degrees
            .iter()
            .map(|&d| {
                let mut times = Vec::new();
                let budget = Instant::now();
                while times.len() < 5 || (times.len() < 51 && budget.elapsed().as_secs_f64() < 1.0)
                {
                    let t = Instant::now();
                    std::hint::black_box(synthesise(&sys, d).expect("synthesis"));
                    times.push(t.elapsed().as_secs_f64());
                }
                times.sort_by(f64::total_cmp);
                format_time(times[times.len() / 2])
            })
            .collect();
        println!("| {n} | {} |", cells.join(" | "));
    }
}

fn format_time(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.0} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}
