//! # domain_rescue: (SR): drones and wheeled robots in search and rescue.
//!
//! Written in our own words from the authors' `domains/rescue/domain_rescue.py`
//! (patras91/rae_release, BSD-3); being ported.
