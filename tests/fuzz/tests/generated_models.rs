//! The `derive_engines` target on 400 pseudo-random inputs (a fixed xorshift sequence):
//! every model it builds must be accepted, and the two evaluators must agree on each.

#[test]
fn generated_models_are_valid_and_the_evaluators_agree() {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for case in 0..400 {
        let len = 16 + (next() % 240) as usize;
        let data: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        let result = std::panic::catch_unwind(|| kanesim_fuzz::derive_engines(&data));
        assert!(
            result.is_ok(),
            "case {case} fails; its model:\n{}",
            kanesim_fuzz::model_of(&data)
        );
    }
}
