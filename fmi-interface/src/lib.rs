//! The interface layer of the project's FMUs, independent of any model: variables and their
//! accessors ([`variable`]), the table macros ([`macros`]), units ([`units`]), capability flags
//! ([`capabilities`]), an FMU's [`Interface`], and what is made from it — the
//! `modelDescription.xml` of FMI 2.0 ([`xml`]) and of FMI 3.0 ([`xml_fmi3`]), the GUID
//! ([`guid`]) and the documentation tables ([`doc`]) — and the one `modelDescription.xml`
//! reader every tool and test uses ([`reader`], for both versions).
//!
//! Each FMU's crate holds its own table (a `static` [`Interface`]); nothing here knows a model.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod capabilities;
pub mod datetime;
pub mod doc;
pub mod guid;
pub mod interface;
pub mod macros;
pub mod reader;
mod reader_fmi3;
pub mod units;
pub mod variable;
pub mod xml;
pub mod xml_fmi3;

pub use capabilities::{Capabilities, ModelExchange};
pub use datetime::{xs_datetime_from_unix, xs_datetime_now};
pub use guid::guid_of;
pub use interface::Interface;
pub use reader::{Document, Element, ModelDescription, ScalarVariable};
pub use units::Unit;
pub use variable::{
    by_name, by_vr, by_vr_indexed, vr_index, vr_index_len, Bound, Causality, Getter, Initial, Kind,
    Setter, Start, TableModel, Variability, Variable, View,
};
pub use xml::fmi2_xml;
pub use xml_fmi3::fmi3_xml;

/// The version every FMU of the project carries (the workspace version).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
