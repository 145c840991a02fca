//! Linker arguments of a Python extension module for a plain `cargo build` (maturin passes
//! its own): on macOS a cdylib that leaves the interpreter's symbols undefined needs
//! `-undefined dynamic_lookup`; elsewhere this adds nothing.

fn main() {
    pyo3_build_config::add_extension_module_link_args();
}
