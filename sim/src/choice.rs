//! The error of a word that must be one of a fixed set: an option's value, a study's
//! configuration, a start, a window, an interpolation. Each `FromStr` of such a choice
//! returns it, so clap and the library say the same thing.

/// A word that is none of the accepted ones.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{given}` (expected {expected})")]
pub struct UnknownChoice {
    /// What the word names (`window`, `start`, …).
    pub what: &'static str,
    /// The word given.
    pub given: String,
    /// The accepted words, as a reader would list them.
    pub expected: &'static str,
}

/// An option's value that does not have the option's form.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{option} expects {expects}, got `{given}`")]
pub struct BadOptionValue {
    /// The option (`--shard`, …).
    pub option: &'static str,
    /// The form it accepts.
    pub expects: &'static str,
    /// The value given.
    pub given: String,
}

#[cfg(test)]
mod tests {
    use crate::spectrum::Window;
    use crate::study::isolation::table::Shard;

    #[test]
    fn the_errors_carry_the_word_and_the_choices() {
        let e = "hannn".parse::<Window>().unwrap_err();
        assert_eq!((e.what, e.given.as_str()), ("window", "hannn"));
        assert_eq!(
            e.to_string(),
            "unknown window `hannn` (expected hann, hamming or rectangular)"
        );
        let bad = "0/3".parse::<Shard>().unwrap_err();
        assert_eq!((bad.option, bad.given.as_str()), ("--shard", "0/3"));
        assert_eq!(
            bad.to_string(),
            "--shard expects K/N with 1 <= K <= N, got `0/3`"
        );
    }
}
