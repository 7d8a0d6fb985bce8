//! The direct solver's symbolic analysis: what it reports of the work.

/// The flop count of a factorization: nothing for one cell; for two
/// coupled cells one division and one multiply-add (3 flops); a 50×50 map
/// about 5.5 × 10⁶; and the `n^{3/2}` growth of nested dissection.
#[test]
fn factor_flops_count_the_supernodal_work() {
    let flops = |r, c| {
        sculpt_harmonic::GridSymbolic::new(r, c)
            .unwrap()
            .factor_flops()
    };
    assert_eq!(flops(1, 1), 0.0);
    assert_eq!(flops(1, 2), 3.0);
    let f50 = flops(50, 50);
    assert!((4.5e6..6.5e6).contains(&f50), "{f50:e}");
    let growth = flops(100, 100) / f50;
    assert!(
        (5.0..12.0).contains(&growth),
        "×{growth} from 50² to 100² cells"
    );
}
