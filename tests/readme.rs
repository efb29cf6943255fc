//! The README says what the code decides: its results table is the generated one and
//! its variable tables list every parameter the descriptors declare.

use posereg::paper;
use posereg::parameters::{Param, PLANT, REGULATOR, START_POSE};

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

#[test]
fn the_results_table_is_the_generated_one() {
    let readme = readme();
    let (_, rest) = readme.split_once(paper::RESULTS_BEGIN).expect("the README marks the results table");
    let (table, _) = rest.split_once(paper::RESULTS_END).expect("the README marks the end of the results table");
    assert_eq!(table.trim(), paper::results_table().unwrap().trim(), "run `cargo xtask results` to regenerate it");
}

#[test]
fn the_variable_tables_list_every_parameter() {
    let readme = readme();
    let (_, variables) = readme.split_once("## Variables").unwrap();
    let (variables, _) = variables.split_once("\n## ").unwrap();
    let rows: Vec<&str> = variables.lines().filter(|l| l.starts_with("| ")).collect();
    fn names<S>(table: &[Param<S>]) -> Vec<&'static str> {
        table.iter().map(|p| p.parameter.name()).collect()
    }
    for name in [names(REGULATOR), names(START_POSE), names(PLANT)].concat() {
        let listed = rows.iter().any(|row| {
            let first = row.split('|').nth(1).unwrap_or("");
            first.split(',').any(|n| n.trim() == name)
        });
        assert!(listed, "the README's variable tables do not list '{name}'");
    }
}
