//! modelDescription.xml: an insta snapshot, and fmi-schema reads it back to the interface table.

use fmi_schema::fmi2::{Causality, Fmi2ModelDescription, ScalarVariableElement};
use fmi_schema::traits::FmiModelDescription;
use slipwalk_fmu::variables::{Kind, UNITS, VARIABLES};
use slipwalk_fmu::{CONTROL_PERIOD, MODEL_IDENTIFIER, guid, model_description};

#[test]
fn model_description_snapshot() {
    insta::assert_snapshot!(model_description());
}

#[test]
fn fmi_schema_reads_back_the_interface() {
    let md = Fmi2ModelDescription::deserialize(&model_description()).expect("fmi-schema parses it");
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.guid, guid());
    let cs = md.co_simulation.as_ref().expect("a CoSimulation element");
    assert_eq!(cs.model_identifier, MODEL_IDENTIFIER);
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
    assert_eq!(cs.can_serialize_fmu_state, Some(true));
    let step = md.default_experiment.as_ref().and_then(|d| d.step_size);
    assert_eq!(step, Some(CONTROL_PERIOD));
    let units: Vec<&str> = md
        .unit_definitions
        .as_ref()
        .map(|u| u.units.iter().map(|u| u.name.as_str()).collect())
        .unwrap_or_default();
    assert_eq!(units, UNITS.map(|(n, _)| n));
    let vars: Vec<_> = md.get_model_variables().collect();
    assert_eq!(vars.len(), VARIABLES.len());
    for (vr, (read, v)) in vars.iter().zip(VARIABLES).enumerate() {
        assert_eq!(read.name, v.name);
        assert_eq!(read.value_reference as usize, vr);
        let causality = match read.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            ref other => panic!("{}: unexpected causality {other:?}", v.name),
        };
        assert_eq!(causality, v.slot.causality(), "{}", v.name);
        let kind = match &read.elem {
            ScalarVariableElement::Real(_) => Kind::Real,
            ScalarVariableElement::Integer(_) => Kind::Integer,
            ScalarVariableElement::Boolean(_) => Kind::Boolean,
            other => panic!("{}: unexpected type {other:?}", v.name),
        };
        assert_eq!(kind, v.slot.kind(), "{}", v.name);
        if let ScalarVariableElement::Real(r) = &read.elem {
            assert_eq!(r.start.is_some(), causality != "output", "{}", v.name);
        }
    }
    let outputs = md.model_structure.outputs.unknowns.len();
    assert_eq!(
        outputs,
        VARIABLES
            .iter()
            .filter(|v| v.slot.causality() == "output")
            .count()
    );
}
