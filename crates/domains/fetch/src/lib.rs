//! # domain_fetch: (CR): a chargeable robot collecting objects, with emergencies.
//!
//! Written in our own words from the authors' `domains/fetch/domain_fetch.py`
//! (patras91/rae_release, BSD-3); being ported.
