//! Help lines for syntax errors: the syntax of the statement or property the error is in.

use crate::diag::Diagnostic;

/// The help of a syntax error until the statement it is in replaces it with its syntax.
pub(super) const GENERIC_HELP: &str = "see docs/LANGUAGE.md for the syntax of each statement";

/// The syntax of each statement and property, for the help line of a syntax error in it.
fn syntax_of(keyword: &str) -> Option<&'static str> {
    Some(match keyword {
        "model" => "the syntax is `model NAME [\"title\"]`",
        "gravity" => "the syntax is `gravity off` or `gravity G [UNIT] along AXIS`",
        "param" => "the syntax is `param NAME = VALUE [UNIT] [\"description\"]`",
        "input" => "the syntax is `input NAME = VALUE [UNIT] [\"description\"]`",
        "signal" => "the syntax is `signal NAME [\"description\"]`",
        "body" => "the syntax is `body NAME {`, one property per line, then `}`",
        "constraint" => {
            "the syntax is `constraint COORD = EXPR`, `constraint EXPR = EXPR [dependent COORD]` or `constraint speed EXPR = EXPR [dependent SPEED]`"
        }
        "rolling" => {
            "the syntax is `rolling WHEEL radius R [UNIT] axle AXIS dependent SPEED, SPEED [height COORD]`"
        }
        "init" => "the syntax is `init NAME = VALUE [UNIT]`",
        "force" => {
            "the syntax is `force NAME between P1 P2 [spring K] [damper C] [length L]` or `force NAME on P vector (X, Y, Z) [in FRAME] [react BODY]`"
        }
        "moment" => "the syntax is `moment NAME on BODY vector (X, Y, Z) [in FRAME] [react BODY]`",
        "output" => "the syntax is `output NAME = EXPR`",
        "parent" => "the syntax is `parent BODY` or `parent N`",
        "at" => "the syntax is `at (X, Y, Z)`",
        "orient" => "the syntax is `orient AXIS ANGLE [UNIT]`, e.g. `orient z 90 deg`",
        "joint" => "the syntax is `joint KIND [AXIS] [coord NAME] [speed NAME] [driven EXPR]`",
        "mass" => "the syntax is `mass VALUE [UNIT]`",
        "cm" => "the syntax is `cm (X, Y, Z)`",
        "inertia" => "the syntax is `inertia (IXX, IYY, IZZ)` or `inertia [[..], [..], [..]]`",
        "spring" => "the syntax is `spring K [UNIT] [free Q0 [UNIT]]`",
        "damper" => "the syntax is `damper C [UNIT]`",
        "point" => "the syntax is `point NAME (X, Y, Z)`",
        "speed" => {
            "the syntax is `speed NAME` (a body property: the joint's speed) or `speed NAME = EXPR` (a statement: that speed's definition)"
        }
        _ => return None,
    })
}

/// Replaces the generic help of a syntax error by the syntax of the statement it is in.
pub(super) fn with_syntax(mut d: Diagnostic, keyword: &str) -> Diagnostic {
    if d.help.as_deref() == Some(GENERIC_HELP)
        && let Some(s) = syntax_of(keyword)
    {
        d.help = Some(s.to_string());
    }
    d
}
