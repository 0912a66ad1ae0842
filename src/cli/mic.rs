//! `powerpack mic`: the certified maximum inscribed circle.

use super::*;

pub(crate) fn mic(name: Option<&str>, polygon: Option<&Path>, json: bool) -> Result<(), CliError> {
    let domain = load_domain(name, polygon)?;
    let c = powerpack::skeleton::polygon_mic(domain.outer(), domain.holes())?;
    if json {
        outln!(
            "{}",
            serde_json::json!({
                "cx": c.center_approx.x,
                "cy": c.center_approx.y,
                "r": c.radius,
                "gap": c.gap,
                "shrink": c.shrink,
            })
        );
    } else {
        outln!(
            "{:?} {:?} {:?}",
            c.center_approx.x,
            c.center_approx.y,
            c.radius
        );
    }
    Ok(())
}
