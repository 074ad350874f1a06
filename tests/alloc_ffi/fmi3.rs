//! The FMI 3.0 counterpart of [`super::Fmu`]: one instance driven through the FMI 3.0
//! functions the product's library exports beside the FMI 2.0 ones, linked into the test
//! binary (`rehab_fmu::fmi3_functions()`) and driven in-process with fmi-import's FMI 3.0
//! importer ([`Library3::in_process`]), logging to the same counting [`Log`].

use super::{allocations, check, Log};
use fmi_import::fmi3::ffi::{fmi3InstanceEnvironment, fmi3Status, fmi3String};
use fmi_import::fmi3::{Instance3, Library3, ModelDescription3};

/// FMI 3.0's logger is not variadic: it hands over the finished text, counted as is.
unsafe extern "C" fn count_line(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: the environment is the boxed `Log` of the instance, alive as long as it is;
    // the strings are NULL or NUL-terminated.
    unsafe { (*(env as *const Log)).record(status, category, message) }
}

/// One in-process FMI 3.0 instance, logging to a counting [`Log`].
pub struct Fmu3 {
    pub inst: Instance3,
    pub md: ModelDescription3,
    // Boxed: the instance keeps a pointer to it. Declared after `inst`, so dropped after it.
    pub log: Box<Log>,
}

impl Fmu3 {
    /// `identifier` is the modelIdentifier (`RehabController`, `Leg2Dof`).
    pub fn instantiate(identifier: &str, logging_on: bool) -> Fmu3 {
        let entry =
            rehab_fmu::models::find(identifier).unwrap_or_else(|| panic!("no model {identifier}"));
        let md = ModelDescription3::parse(&entry.model_description_fmi3().unwrap()).unwrap();
        let log = Log::new();
        // SAFETY: the table is this test binary's own exports, the FMI 3.0 functions of the
        // product's models.
        let library = unsafe { Library3::in_process(rehab_fmu::fmi3_functions()) };
        let before = allocations();
        // SAFETY: count_line only reads the boxed Log, which outlives the instance.
        let inst = unsafe {
            library.instantiate_co_simulation_with_logger(
                identifier,
                &md.instantiation_token,
                None,
                logging_on,
                (&*log as *const Log).cast_mut().cast(),
                count_line,
            )
        }
        .unwrap_or_else(|e| panic!("fmi3InstantiateCoSimulation: {e} {}", log.last_message()));
        // The counter sees the FMU's own allocations: a zero below is not a blind spot.
        assert!(allocations() > before, "instantiating allocates");
        Fmu3 { inst, md, log }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.md
            .vr(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .0
    }

    pub fn vrs<const N: usize>(&self, names: [&str; N]) -> [u32; N] {
        names.map(|n| self.vr(n))
    }

    /// fmi3EnterInitializationMode and fmi3ExitInitializationMode, both checked.
    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        let s = self.inst.enter_initialization_mode(None, start, stop);
        check(s, "fmi3EnterInitializationMode", &self.log);
        let s = self.inst.exit_initialization_mode();
        check(s, "fmi3ExitInitializationMode", &self.log);
    }
}
