//! A compiled model: what the pipeline hands to both back ends.

use super::constants::Constants;
use super::derive::Function;
use crate::model::Model;

/// A compiled model: the typed model and its generated functions.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    /// The validated model.
    pub model: Model,
    /// The model file's text (the macro `include_str!`s the file itself).
    pub source: String,
    /// The inverse kinematics, if the model has `[ik]`.
    pub ik: Option<crate::ik::Ik>,
    /// The numbers both back ends need besides the programs.
    pub constants: Constants,
    /// The functions, in the order they are emitted.
    pub functions: Vec<Function>,
    /// Other files the model was built from (`[model] urdf`): the generated module
    /// `include_bytes!`s them so that cargo rebuilds when they change.
    pub inputs: Vec<std::path::PathBuf>,
    /// The model's warnings ([`Model::warnings`], whose spans are in [`Compiled::source`])
    /// located in the files they are about, ready to render: the model file, and for a
    /// `[model] urdf` model the URDF where a frame it gives is warned about. Empty when
    /// there are none.
    pub warnings: Vec<crate::model::Diagnostics>,
}

impl Compiled {
    /// The function named `name`.
    pub fn function(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }

    /// The tool body, whose pose `forward_kinematics` returns.
    pub fn tool(&self) -> crate::ids::BodyId {
        self.constants.tool
    }
}
