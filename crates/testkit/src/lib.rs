//! Statistical test harness (filled in below).
