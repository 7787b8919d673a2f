//! Every numbered example runs to completion: each is paired by number and
//! name with the Python example of the same job (`examples/NN_name.py`), and
//! asserts what it prints (verified plans, clear paths, the conclusions).

#[path = "../examples/01_thesis_line.rs"]
mod thesis_line;

#[path = "../examples/02_stationary_robot.rs"]
mod stationary_robot;

#[path = "../examples/03_adaptive_control.rs"]
mod adaptive_control;

#[path = "../examples/04_section_6_4.rs"]
mod section_6_4;

#[path = "../examples/05_conflict_resolution.rs"]
mod conflict_resolution;

#[test]
fn example_01_thesis_line() {
    thesis_line::main();
}

#[test]
fn example_02_stationary_robot() {
    stationary_robot::main();
}

#[test]
fn example_03_adaptive_control() {
    adaptive_control::main();
}

#[test]
fn example_04_section_6_4() {
    section_6_4::main();
}

#[test]
fn example_05_conflict_resolution() {
    conflict_resolution::main();
}

#[path = "../examples/06_robot_cell.rs"]
mod robot_cell;

#[test]
fn example_06_robot_cell() {
    robot_cell::main();
}
