//! `powerpack skeleton`: the straight skeleton (`powerpack::skeleton::of_domain`) and its outputs.

use super::*;

/// The `--weights` argument: a file's numbers if a file of that name exists, else the
/// argument's own (separated by commas or white space). Counts and values are checked
/// by `StraightSkeleton::with_weights`.
pub(crate) fn parse_weights(arg: &str) -> Result<Vec<f64>, CliError> {
    let path = Path::new(arg);
    let text = if path.is_file() {
        read_input(path)?
    } else {
        arg.to_string()
    };
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| CliError::Weights(t.to_string()))
        })
        .collect()
}

/// The files `powerpack skeleton` may write.
pub(crate) struct SkeletonOutputs<'a> {
    pub(crate) svg: Option<&'a Path>,
    pub(crate) nodes: Option<&'a Path>,
    pub(crate) json: Option<&'a Path>,
}

pub(crate) fn skeleton(
    name: Option<&str>,
    polygon: Option<&Path>,
    weights: Option<&str>,
    out: SkeletonOutputs<'_>,
) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let weights = weights.map(parse_weights).transpose()?;
    let (s, file_weights) = powerpack::skeleton::of_domain(&domain, weights.as_deref())?;
    s.validate()?;
    // Every output is made before any is written, so a failure writes none.
    let json = out
        .json
        .map(|_| powerpack::io::skeleton_json::to_json(&domain, &s, &file_weights));
    if let Some(path) = out.nodes {
        let mut events: Vec<[f64; 3]> = s
            .interior_nodes()
            .map(|n| [n.position_approx.x, n.position_approx.y, n.time])
            .collect();
        events.sort_by(|a, b| a.partial_cmp(b).expect("event nodes are finite"));
        let mut text = format!("nodes {}\n", events.len());
        for [x, y, t] in events {
            text.push_str(&format!("{x:?} {y:?} {t:?}\n"));
        }
        write_output(Some(path), &text)?;
    }
    outln!("nodes {}", s.nodes.len());
    outln!("arcs {}", s.arcs.len());
    if let Some(d) = s.deepest_node() {
        outln!(
            "deepest {:?} {:?} time {:?}",
            d.position_approx.x,
            d.position_approx.y,
            d.time
        );
    }
    if let (Some(path), Some(text)) = (out.json, json) {
        write_output(Some(path), &text)?;
    }
    match out.svg {
        Some(path) => write_output(Some(path), &s.to_svg()),
        None => Ok(()),
    }
}
