//! # domain_deliver: (OF): order fulfilment in a warehouse.
//!
//! Written in our own words from the authors' `domains/deliver/domain_deliver.py`
//! (patras91/rae_release, BSD-3); being ported.
