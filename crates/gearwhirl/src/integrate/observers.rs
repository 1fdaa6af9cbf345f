//! Observers (filled in below).
