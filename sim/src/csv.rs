//! CSV writing.
