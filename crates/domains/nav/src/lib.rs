//! # domain_nav: (SD): a robot collecting objects past spring doors.
//!
//! Written in our own words from the authors' `domains/nav/domain_nav.py`
//! (patras91/rae_release, BSD-3); being ported.
