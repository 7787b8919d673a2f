//! Lists the built-in arms' data files (`data/arms/*.toml`) for the registry,
//! so that adding an arm is adding a file.

use std::fmt::Write as _;
use std::path::Path;

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/arms");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("data/arms exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut out = String::from(
        "/// (name, data file text) of every built-in arm but the PUMA 560.\nconst ARM_DATA: &[(&str, &str)] = &[\n",
    );
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
        let stem = f.file_stem().and_then(|s| s.to_str()).expect("UTF-8 file names");
        writeln!(out, "    ({stem:?}, include_str!({:?})),", f.display().to_string()).expect("write to a String");
    }
    out.push_str("];\n");
    let dest = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR is set by cargo")).join("arm_data.rs");
    std::fs::write(dest, out).expect("OUT_DIR is writable");
}
