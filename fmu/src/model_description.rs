//! modelDescription.xml and documentation/index.html, written from [`VARIABLES`]. The GUID is
//! a hash of the interface (FMI version, model identifier, every variable's name, reference,
//! type, causality, variability and unit), so any change of the variable list changes it.

use std::fmt::Write as _;

use crate::markup_escape::escape;
use crate::slave::CONTROL_PERIOD;
use crate::variables::{Kind, Parameters, Slot, UNITS, VARIABLES};

/// The model identifier: the binary is `binaries/linux64/SlipwalkController.so`.
pub const MODEL_IDENTIFIER: &str = "SlipwalkController";

/// 128-bit FNV-1a.
fn fnv1a_128(bytes: impl Iterator<Item = u8>) -> u128 {
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in bytes {
        h ^= b as u128;
        h = h.wrapping_mul(PRIME);
    }
    h
}

/// The interface's text the GUID hashes.
fn interface_text() -> String {
    let mut s = format!("fmi2.0;CoSimulation;{MODEL_IDENTIFIER}\n");
    for (vr, v) in VARIABLES.iter().enumerate() {
        let _ = writeln!(
            s,
            "{vr};{};{:?};{};{};{}",
            v.name,
            v.slot.kind(),
            v.slot.causality(),
            v.slot.variability(),
            v.unit.unwrap_or("")
        );
    }
    s
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the interface.
pub fn guid() -> String {
    let h = fnv1a_128(interface_text().bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The `<Real/>`/`<Integer/>`/`<Boolean/>` element of a variable.
fn type_element(slot: Slot, unit: Option<&str>, parameters: &Parameters) -> String {
    let unit = unit
        .map(|u| format!(" unit=\"{}\"", escape(u)))
        .unwrap_or_default();
    match slot {
        Slot::Parameter(i) => format!("<Real{unit} start=\"{:?}\"/>", parameters.values[i]),
        Slot::RealInput(_) => format!("<Real{unit} start=\"0.0\"/>"),
        Slot::BooleanInput(_) => "<Boolean start=\"false\"/>".into(),
        Slot::RealOutput(_) => format!("<Real{unit}/>"),
        Slot::IntegerOutput(_) => "<Integer/>".into(),
    }
}

/// The model description. Parameter start values are the paper's ([`slipwalk::Config::paper`]).
pub fn model_description() -> String {
    let parameters = Parameters::default();
    let mut x = String::new();
    let _ = write!(
        x,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="{MODEL_IDENTIFIER}"
  guid="{guid}"
  description="Biped walking controller: SLIP stiffness optimization and hierarchical QP (Shi et al., Sensors 2021), 500 Hz"
  generationTool="slipwalk {version}"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="{MODEL_IDENTIFIER}"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
"#,
        guid = guid(),
        version = env!("CARGO_PKG_VERSION"),
    );
    for (name, [kg, m, s, rad]) in UNITS {
        let mut base = String::new();
        for (key, e) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if e != 0 {
                let _ = write!(base, " {key}=\"{e}\"");
            }
        }
        let _ = writeln!(
            x,
            "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>",
            escape(name)
        );
    }
    x.push_str(
        "  </UnitDefinitions>\n  <LogCategories>\n    <Category name=\"logStatusError\" \
         description=\"Refused calls and invalid values\"/>\n    <Category name=\"logEvents\" \
         description=\"State transitions (with loggingOn)\"/>\n  </LogCategories>\n",
    );
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"0.0\" stopTime=\"20.0\" stepSize=\"{CONTROL_PERIOD}\"/>"
    );
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in VARIABLES.iter().enumerate() {
        let initial = match v.slot {
            Slot::Parameter(_) => " initial=\"exact\"",
            _ => "",
        };
        let _ = writeln!(
            x,
            "    <!-- {index} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" \
             description=\"{}\" causality=\"{}\" variability=\"{}\"{initial}>\n      {}\n    \
             </ScalarVariable>",
            v.name,
            escape(v.description),
            v.slot.causality(),
            v.slot.variability(),
            type_element(v.slot, v.unit, &parameters),
            index = vr + 1,
        );
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let outputs = || {
        VARIABLES
            .iter()
            .enumerate()
            .filter(|(_, v)| v.slot.causality() == "output")
    };
    for (vr, _) in outputs() {
        let _ = writeln!(x, "      <Unknown index=\"{}\"/>", vr + 1);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for (vr, _) in outputs() {
        let _ = writeln!(x, "      <Unknown index=\"{}\"/>", vr + 1);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// documentation/index.html: what the FMU does and its variable table.
pub fn documentation() -> String {
    let parameters = Parameters::default();
    let mut h = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{MODEL_IDENTIFIER}</title>\
         </head><body>\n<h1>{MODEL_IDENTIFIER}</h1>\n<p>The slipwalk biped walking controller \
         (Shi et al., <i>Biped Walking Based on Stiffness Optimization and Hierarchical Quadratic \
         Programming</i>, Sensors 2021) as an FMI 2.0 Co-Simulation FMU. It runs at 500 Hz: a \
         doStep of any length runs the 2 ms ticks that fall in it with the inputs set before it, \
         and the outputs hold the last tick. Exchange sensors and torques every 2 ms. Parameters \
         are fixed: set them before fmi2ExitInitializationMode. Non-finite inputs are refused \
         with fmi2Error and the previous value is kept. GUID {}.</p>\n<table border=\"1\">\n\
         <tr><th>vr</th><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th>\
         <th>description</th></tr>\n",
        guid()
    );
    for (vr, v) in VARIABLES.iter().enumerate() {
        let start = match v.slot {
            Slot::Parameter(i) => format!("{}", parameters.values[i]),
            Slot::RealInput(_) => "0".into(),
            Slot::BooleanInput(_) => "false".into(),
            _ => String::new(),
        };
        let kind = match v.slot.kind() {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
        };
        let _ = writeln!(
            h,
            "<tr><td>{vr}</td><td>{}</td><td>{}</td><td>{kind}</td><td>{}</td><td>{start}</td>\
             <td>{}</td></tr>",
            v.name,
            v.slot.causality(),
            v.unit.unwrap_or(""),
            escape(v.description)
        );
    }
    h.push_str("</table>\n</body></html>\n");
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guid_changes_with_the_interface() {
        let a = fnv1a_128(interface_text().bytes());
        let mut changed = interface_text();
        changed.push_str("42;extra;Real;output;discrete;m\n");
        assert_ne!(a, fnv1a_128(changed.bytes()));
        assert_eq!(guid().len(), 38);
        assert_eq!(guid(), guid());
    }
}
