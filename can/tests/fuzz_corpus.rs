//! The fuzz target's body on stable Rust: the seed corpus (fixture logs and the ARS408
//! vectors, written by `scripts/fuzz_corpus.py`), then seeded random inputs.

#[path = "../fuzz/fuzz_targets/stream.rs"]
mod stream;

use rand::{Rng, SeedableRng};

#[test]
fn the_seed_corpus_runs_clean() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/fuzz/corpus/decode_assemble");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("corpus directory") {
        let bytes = std::fs::read(entry.unwrap().path()).unwrap();
        stream::run(&bytes);
        n += 1;
    }
    assert!(n >= 2, "only {n} corpus files");
}

#[test]
fn random_inputs_never_panic() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0xF022);
    for _ in 0..3000 {
        let len = rng.gen_range(0..600);
        let input: Vec<u8> = (0..len).map(|_| rng.gen()).collect();
        stream::run(&input);
    }
}
