//! The machine's float64 GEMM peak, the limit D_f's figures are quoted against:
//! `cargo bench -p deformseg --bench gemm_peak`. faer's own GEMM on 2048 × 2048 × 2048 `f64`
//! matrices, on one thread and on all of rayon's; criterion's throughput is then GFLOP/s
//! (2 · 2048³ floating-point operations per multiplication).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

const SIZE: usize = 2048;

fn gemm_peak(c: &mut Criterion) {
    let a = Mat::<f64>::from_fn(SIZE, SIZE, |i, j| ((i * 7 + j * 13) % 101) as f64 * 0.01);
    let b = Mat::<f64>::from_fn(SIZE, SIZE, |i, j| ((i * 11 + j * 3) % 97) as f64 * 0.01);
    let mut out = Mat::<f64>::zeros(SIZE, SIZE);
    let mut group = c.benchmark_group("gemm_peak");
    group.sample_size(10);
    group.throughput(Throughput::Elements(2 * (SIZE as u64).pow(3)));
    let threads = rayon::current_num_threads();
    for (label, par) in [
        ("2048³ f64, one thread".to_owned(), Par::Seq),
        (format!("2048³ f64, {threads} threads"), Par::rayon(threads)),
    ] {
        group.bench_function(&label, |bench| {
            bench.iter(|| {
                matmul(
                    out.as_mut(),
                    Accum::Replace,
                    a.as_ref(),
                    b.as_ref(),
                    1.0,
                    par,
                );
            })
        });
    }
    group.finish();
}

criterion_group!(benches, gemm_peak);
criterion_main!(benches);
