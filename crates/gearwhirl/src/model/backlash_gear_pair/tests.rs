//! Model-level tests of the backlash gear pair.
