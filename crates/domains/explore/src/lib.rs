//! # domain_explore: (EE): a UAV and rovers surveying terrain.
//!
//! Written in our own words from the authors' `domains/explore/domain_explore.py`
//! (patras91/rae_release, BSD-3); being ported.
