//! `powerpack stress`: adversarial inputs through the whole pipeline.

use super::*;

pub(crate) struct StressArgs<'a> {
    pub(crate) cases: u64,
    pub(crate) seed: u64,
    pub(crate) start: u64,
    pub(crate) generators: &'a [String],
    pub(crate) naive: bool,
    pub(crate) markdown: Option<&'a Path>,
    pub(crate) quiet: bool,
}

pub(crate) fn stress(a: &StressArgs) -> Result<(), CliError> {
    use powerpack::stress::{self, Generator, StressOptions};
    use std::io::IsTerminal;
    let generators = if a.generators.is_empty() {
        Generator::ALL.to_vec()
    } else {
        a.generators
            .iter()
            .map(|n| {
                Generator::from_name(n).ok_or_else(|| {
                    let names: Vec<&str> = Generator::ALL.iter().map(|g| g.name()).collect();
                    CliError::Generator(n.clone(), names.join(", "))
                })
            })
            .collect::<Result<Vec<_>, _>>()?
    };
    let options = StressOptions {
        cases: a.cases,
        seed: a.seed,
        start: a.start,
        generators,
        naive: a.naive,
    };
    let bar = if a.quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(a.cases);
        b.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {bar:30} {pos}/{len} cases {eta}")
                .expect("a valid template"),
        );
        b
    };
    let report = stress::run(&options, |done| bar.set_position(done));
    bar.finish_and_clear();
    out!("{}", report.summary());
    if let Some(path) = a.markdown {
        write_output(Some(path), &report.to_markdown())?;
    }
    match report.failure_count() {
        0 => Ok(()),
        n => Err(CliError::StressFailed(n)),
    }
}
