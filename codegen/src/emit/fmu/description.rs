//! `modelDescription.xml` of an FMI 2.0 FMU: both interfaces, the unit definitions, one
//! scalar variable per state, derivative, parameter, input and output (in value-reference
//! order), and the model structure.

use std::fmt::Write;

use super::FmuStarts;
use super::units::{si_unit, state_units};

/// One `ScalarVariable`.
struct Variable {
    name: String,
    causality: &'static str,
    variability: &'static str,
    initial: Option<&'static str>,
    description: Option<String>,
    start: Option<f64>,
    unit: Option<String>,
    /// For a derivative: the 1-based index of its state.
    derivative: Option<usize>,
}

impl Variable {
    fn continuous(name: String, causality: &'static str, initial: Option<&'static str>) -> Self {
        Self {
            name,
            causality,
            variability: "continuous",
            initial,
            description: None,
            start: None,
            unit: None,
            derivative: None,
        }
    }
}

/// The variables in value-reference order (a variable's index is its reference + 1).
fn variables(model: &modeldsl::Model, starts: &FmuStarts) -> Vec<Variable> {
    let n = model.speeds.len();
    let mut state_names: Vec<String> = model
        .speeds
        .iter()
        .map(|s| model.coords[s.coord].name.clone())
        .collect();
    state_names.extend(model.speeds.iter().map(|s| s.name.clone()));
    // Per state: its unit and its derivative's.
    let units: Vec<(Option<&str>, Option<&str>)> = (0..2 * n)
        .map(|i| {
            let u = state_units(model, model.speeds[i % n].coord);
            if i < n {
                (u.map(|u| u.coordinate), u.map(|u| u.speed))
            } else {
                (u.map(|u| u.speed), u.map(|u| u.acceleration))
            }
        })
        .collect();
    let mut vars = Vec::new();
    for (i, name) in state_names.iter().enumerate() {
        let mut v = Variable::continuous(name.clone(), "local", Some("exact"));
        v.start = Some(starts.states[i]);
        v.unit = units[i].0.map(str::to_string);
        v.description = Some(if i < n {
            format!("free coordinate of body `{}`", body_of(model, i))
        } else {
            let coord = &model.coords[model.speeds[i - n].coord].name;
            format!("generalized speed (the rate of `{coord}` is a function of it)")
        });
        vars.push(v);
    }
    for (i, name) in state_names.iter().enumerate() {
        let mut v = Variable::continuous(format!("der({name})"), "local", Some("calculated"));
        v.derivative = Some(i + 1);
        v.unit = units[i].1.map(str::to_string);
        vars.push(v);
    }
    for (i, p) in model.params.iter().enumerate() {
        let calculated = starts.calculated[i];
        vars.push(Variable {
            name: p.name.clone(),
            causality: if calculated {
                "calculatedParameter"
            } else {
                "parameter"
            },
            variability: "tunable",
            initial: Some(if calculated { "calculated" } else { "exact" }),
            description: p.doc.clone(),
            start: (!calculated).then_some(starts.params[i]),
            unit: p.unit.as_deref().and_then(si_unit),
            derivative: None,
        });
    }
    for (i, u) in model.inputs.iter().enumerate() {
        let mut v = Variable::continuous(u.name.clone(), "input", None);
        v.start = Some(starts.inputs[i]);
        v.description = u.doc.clone();
        v.unit = u.unit.as_deref().and_then(si_unit);
        vars.push(v);
    }
    for y in &model.outputs {
        vars.push(Variable::continuous(
            y.name.clone(),
            "output",
            Some("calculated"),
        ));
    }
    vars
}

fn body_of(model: &modeldsl::Model, speed: usize) -> &str {
    let coord = &model.coords[model.speeds[speed].coord];
    &model.bodies[coord.body].name
}

/// `modelDescription.xml` for the model, with identifier, GUID and generating tool.
pub fn model_description(
    model: &modeldsl::Model,
    starts: &FmuStarts,
    identifier: &str,
    guid: &str,
    tool: &str,
) -> String {
    let vars = variables(model, starts);
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let description = model.title.as_deref().unwrap_or(&model.name);
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" generationTool=\"{}\" variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">",
        esc(&model.name),
        esc(guid),
        esc(description),
        esc(tool)
    );
    x.push_str(
        "  <!-- sources/ holds the Rust the binaries were compiled from, as their record: no C sources, so no SourceFiles (see sources/README.md). -->\n",
    );
    let _ = writeln!(
        x,
        "  <ModelExchange modelIdentifier=\"{identifier}\" completedIntegratorStepNotNeeded=\"true\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>"
    );
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{identifier}\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"true\" maxOutputDerivativeOrder=\"0\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>"
    );
    unit_definitions(&mut x, &vars);
    x.push_str("  <ModelVariables>\n");
    for (k, v) in vars.iter().enumerate() {
        scalar_variable(&mut x, k, v);
    }
    x.push_str("  </ModelVariables>\n");
    model_structure(&mut x, &vars);
    x.push_str("</fmiModelDescription>\n");
    x
}

fn unit_definitions(x: &mut String, vars: &[Variable]) {
    let mut units: Vec<&str> = vars.iter().filter_map(|v| v.unit.as_deref()).collect();
    units.sort_unstable();
    units.dedup();
    if units.is_empty() {
        return;
    }
    x.push_str("  <UnitDefinitions>\n");
    for u in units {
        let _ = writeln!(x, "    <Unit name=\"{}\"/>", esc(u));
    }
    x.push_str("  </UnitDefinitions>\n");
}

fn scalar_variable(x: &mut String, k: usize, v: &Variable) {
    let _ = write!(
        x,
        "    <ScalarVariable name=\"{}\" valueReference=\"{k}\" causality=\"{}\" variability=\"{}\"",
        esc(&v.name),
        v.causality,
        v.variability
    );
    if let Some(i) = v.initial {
        let _ = write!(x, " initial=\"{i}\"");
    }
    if let Some(d) = &v.description {
        let _ = write!(x, " description=\"{}\"", esc(d));
    }
    x.push_str(">\n      <Real");
    if let Some(d) = v.derivative {
        let _ = write!(x, " derivative=\"{d}\"");
    }
    if let Some(u) = &v.unit {
        let _ = write!(x, " unit=\"{}\"", esc(u));
    }
    if let Some(s) = v.start {
        let _ = write!(x, " start=\"{s:?}\"");
    }
    x.push_str("/>\n    </ScalarVariable>\n");
}

/// Outputs, derivatives, and the initial unknowns (every variable computed at
/// initialization: derivatives, calculated parameters, outputs), each by 1-based index
/// in ascending order; each depends on every known (no `dependencies` attribute).
fn model_structure(x: &mut String, vars: &[Variable]) {
    let indices = |keep: &dyn Fn(&Variable) -> bool| -> Vec<usize> {
        (0..vars.len())
            .filter(|&k| keep(&vars[k]))
            .map(|k| k + 1)
            .collect()
    };
    let outputs = indices(&|v| v.causality == "output");
    let derivatives = indices(&|v| v.derivative.is_some());
    let initial = indices(&|v| {
        v.causality == "output" || v.derivative.is_some() || v.causality == "calculatedParameter"
    });
    x.push_str("  <ModelStructure>\n");
    for (tag, list) in [
        ("Outputs", outputs),
        ("Derivatives", derivatives),
        ("InitialUnknowns", initial),
    ] {
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(x, "    <{tag}>");
        for k in list {
            let _ = writeln!(x, "      <Unknown index=\"{k}\"/>");
        }
        let _ = writeln!(x, "    </{tag}>");
    }
    x.push_str("  </ModelStructure>\n");
}

/// `text` escaped for an XML attribute.
fn esc(text: &str) -> String {
    crate::emit::escape::xml_attribute(text)
}
