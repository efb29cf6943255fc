//! Project commands:
//! - `cargo xtask fmu`: release libraries packed into target/fmu/PoseRegulator.fmu and Unicycle.fmu;
//! - `cargo xtask demo`: the FMUs, the Python venv, then the default closed loop through the packed FMUs;
//! - `cargo xtask test`: every Rust test, the FMUs, the venv, every Python test.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// (modelIdentifier, crate, library file stem, description binary)
const MODELS: [(&str, &str, &str, &str); 2] = [
    ("PoseRegulator", "pose-regulator-fmu", "pose_regulator_fmu", "pose-regulator-description"),
    ("Unicycle", "unicycle-fmu", "unicycle_fmu", "unicycle-description"),
];

type Result<T = ()> = std::result::Result<T, String>;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask sits in the workspace").to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root().join("target"))
}

fn run(cmd: &mut Command) -> Result {
    println!("+ {cmd:?}");
    let status = cmd.status().map_err(|e| format!("cannot run {cmd:?}: {e}"))?;
    status.success().then_some(()).ok_or_else(|| format!("{cmd:?} failed: {status}"))
}

fn output(cmd: &mut Command) -> Result<String> {
    let out = cmd.output().map_err(|e| format!("cannot run {cmd:?}: {e}"))?;
    if !out.status.success() {
        return Err(format!("{cmd:?} failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    String::from_utf8(out.stdout).map_err(|e| e.to_string())
}

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(root());
    c
}

/// Builds the release libraries and packs each FMU from its library and the XML its
/// description binary writes.
fn fmu() -> Result<Vec<PathBuf>> {
    let mut build = cargo();
    build.args(["build", "--release"]);
    for (_, krate, _, _) in MODELS {
        build.args(["-p", krate]);
    }
    run(&mut build)?;
    let release = target_dir().join("release");
    let out_dir = target_dir().join("fmu");
    fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    let mut written = Vec::new();
    for (id, _, stem, describe) in MODELS {
        let xml = output(&mut Command::new(release.join(describe)))?;
        let library = fs::read(release.join(format!("lib{stem}.so"))).map_err(|e| format!("{stem}: {e}"))?;
        let path = out_dir.join(format!("{id}.fmu"));
        pack(&path, &xml, id, &library)?;
        println!("wrote {}", path.display());
        written.push(path);
    }
    Ok(written)
}

fn pack(path: &Path, xml: &str, id: &str, library: &[u8]) -> Result {
    let file = fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, &[u8]); 2] =
        [("modelDescription.xml".into(), xml.as_bytes()), (format!("binaries/linux64/{id}.so"), library)];
    for (name, bytes) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// The Python venv under target/, installed from the pinned requirements; reinstalled
/// only when they change.
fn venv() -> Result<PathBuf> {
    let dir = target_dir().join("venv");
    let python = dir.join("bin/python");
    let requirements = root().join("tests/python/requirements.txt");
    let wanted = fs::read_to_string(&requirements).map_err(|e| e.to_string())?;
    let stamp = dir.join("requirements.installed");
    if python.exists() && fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return Ok(python);
    }
    let system = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    run(Command::new(system).args(["-m", "venv", "--clear"]).arg(&dir))?;
    run(Command::new(&python)
        .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r"])
        .arg(&requirements))?;
    fs::write(&stamp, wanted).map_err(|e| e.to_string())?;
    Ok(python)
}

fn demo() -> Result {
    fmu()?;
    let python = venv()?;
    run(Command::new(python).arg(root().join("xtask/demo.py")).arg(target_dir()).current_dir(root()))
}

fn test() -> Result {
    let started = Instant::now();
    run(cargo().args(["test", "--workspace", "--release"]))?;
    run(cargo().args(["build", "--release", "-p", "posereg-cli"]))?; // the Python tests compare with it
    fmu()?;
    let python = venv()?;
    run(Command::new(python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "tests/python"])
        .env("POSEREG_TARGET_DIR", target_dir())
        .current_dir(root()))?;
    println!("cargo xtask test: all passed in {:.0} s", started.elapsed().as_secs_f64());
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu().map(|_| ()),
        Some("demo") => demo(),
        Some("test") => test(),
        _ => Err("usage: cargo xtask (fmu | demo | test)".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
