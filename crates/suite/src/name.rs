//! Domain names, as problem files and the CLI give them.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// A domain this project knows, by the reference's name (Mobipick is ours).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DomainName {
    /// The paper's mobile manipulator collecting objects (the default).
    Mobipick,
    /// "CR": a chargeable robot collecting objects, with emergencies.
    Fetch,
    /// "SD": a robot collecting objects past spring doors.
    Nav,
    /// "EE": a UAV and rovers surveying terrain.
    Explore,
    /// "SR": drones and wheeled robots in search and rescue.
    Rescue,
    /// "OF": order fulfilment in a warehouse.
    Deliver,
}

impl DomainName {
    /// Every name, Mobipick first.
    pub const ALL: [DomainName; 6] = [
        DomainName::Mobipick,
        DomainName::Fetch,
        DomainName::Nav,
        DomainName::Explore,
        DomainName::Rescue,
        DomainName::Deliver,
    ];

    /// The name as files and the CLI spell it.
    pub fn as_str(self) -> &'static str {
        match self {
            DomainName::Mobipick => "mobipick",
            DomainName::Fetch => "fetch",
            DomainName::Nav => "nav",
            DomainName::Explore => "explore",
            DomainName::Rescue => "rescue",
            DomainName::Deliver => "deliver",
        }
    }
}

impl fmt::Display for DomainName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A domain name nobody knows, or a `domain` key that is not a string.
#[derive(Debug, Error, PartialEq)]
pub enum NameError {
    /// The name is none of [`DomainName::ALL`].
    #[error("unknown domain {0:?}: the known domains are mobipick, fetch, nav, explore, rescue, deliver")]
    Unknown(String),
    /// The file's top-level `domain` is there but not a string.
    #[error(
        "`domain` must be a string naming one of mobipick, fetch, nav, explore, rescue, deliver"
    )]
    NotAString,
}

impl FromStr for DomainName {
    type Err = NameError;
    fn from_str(s: &str) -> Result<Self, NameError> {
        DomainName::ALL
            .into_iter()
            .find(|d| d.as_str() == s)
            .ok_or_else(|| NameError::Unknown(s.to_string()))
    }
}

/// The domain a problem or scenario file names at its top (`domain =
/// "rescue"`); a file without the key is Mobipick's. Only the top-level key
/// is read, so a file that is not valid TOML is left to its domain's own
/// parser to report (it is Mobipick's unless a `domain` line says otherwise).
pub fn domain_of(text: &str) -> Result<DomainName, NameError> {
    match text.parse::<toml::Table>() {
        Ok(table) => match table.get("domain") {
            None => Ok(DomainName::Mobipick),
            Some(toml::Value::String(s)) => s.parse(),
            Some(_) => Err(NameError::NotAString),
        },
        // Not TOML: look for a top-level `domain = "..."` line before any table.
        Err(_) => {
            for line in text.lines() {
                let line = line.trim();
                if line.starts_with('[') {
                    break;
                }
                if let Some(rest) = line.strip_prefix("domain") {
                    if let Some(value) = rest.trim_start().strip_prefix('=') {
                        let value = value.trim().trim_matches('"');
                        return value.parse();
                    }
                }
            }
            Ok(DomainName::Mobipick)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_ones_are_refused_naming_the_known() {
        for d in DomainName::ALL {
            assert_eq!(d.as_str().parse::<DomainName>(), Ok(d));
        }
        let e = "warehouse".parse::<DomainName>().unwrap_err();
        assert!(e.to_string().contains("warehouse") && e.to_string().contains("rescue"));
    }

    #[test]
    fn a_file_names_its_domain_at_the_top_or_is_mobipicks() {
        assert_eq!(domain_of("domain = \"nav\"\n[a]\nx = 1\n"), Ok(DomainName::Nav));
        assert_eq!(domain_of("[robot]\nspeed = 1\n"), Ok(DomainName::Mobipick));
        assert_eq!(domain_of("domain = 3\n"), Err(NameError::NotAString));
        assert_eq!(domain_of("domain = \"x\"\n"), Err(NameError::Unknown("x".into())));
        // Broken TOML below a valid domain line still names the domain.
        assert_eq!(domain_of("domain = \"fetch\"\n[[[\n"), Ok(DomainName::Fetch));
        // A `domain` key inside a table is not the file's domain.
        assert_eq!(domain_of("[t]\ndomain = \"fetch\"\n"), Ok(DomainName::Mobipick));
    }
}
