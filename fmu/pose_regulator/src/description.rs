//! Prints PoseRegulator's modelDescription.xml (a separate binary: two FMU libraries
//! cannot be linked into one program, their C symbols clash).
fn main() -> std::process::ExitCode {
    fmi2_export::print_description::<pose_regulator_fmu::PoseRegulator>()
}
