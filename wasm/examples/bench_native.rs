//! The kinematics benchmarks built natively, so `npm run bench` can print them beside the wasm figures
//! of the same code on the same synthetic bodies (`bench/kinematics.ts` runs the wasm side).
//!
//! `cargo run --release --features synthetic --example bench_native` prints one JSON object:
//! `{"rows":[{"label","vertices"?,"medianMs","runs"}]}`.

use atlas_kinematics::bench;
use std::time::Instant;

fn main() {
    let mut rows = Vec::new();
    for case in bench::cases() {
        let mut run = bench::prepare(&case);
        let mut times = Vec::with_capacity(case.runs());
        for r in 0..case.runs() + 3 {
            let t0 = Instant::now();
            let calls = run.step(r);
            let ms = t0.elapsed().as_secs_f64() * 1e3 / calls as f64;
            if r >= 3 {
                times.push(ms);
            }
        }
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        let vertices = case
            .vertices()
            .map_or(String::new(), |v| format!(",\"vertices\":{v}"));
        rows.push(format!(
            "{{\"label\":\"{} (native)\"{vertices},\"medianMs\":{median},\"runs\":{}}}",
            case.label(),
            times.len()
        ));
    }
    println!("{{\"rows\":[{}]}}", rows.join(","));
}
