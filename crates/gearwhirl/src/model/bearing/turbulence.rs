//! Stand-in.
/// Turbulence models.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurbulenceModel {
    /// Laminar.
    Laminar,
    /// Ng-Pan.
    NgPan,
    /// Constantinescu.
    Constantinescu,
    /// Hirs.
    Hirs,
}
impl TurbulenceModel {
    /// k_z / 12.
    pub fn short_factor(&self, re: f64) -> f64 {
        match self {
            TurbulenceModel::NgPan => (12.0 + 0.0043 * re.powf(0.96)) / 12.0,
            _ => 1.0,
        }
    }
    /// k_x / 12.
    pub fn long_factor(&self, re: f64) -> f64 {
        match self {
            TurbulenceModel::NgPan => (12.0 + 0.0136 * re.powf(0.90)) / 12.0,
            _ => 1.0,
        }
    }
}
/// Turbulence settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turbulence {
    /// Model.
    pub model: TurbulenceModel,
    /// Laminar below this Re if set.
    pub laminar_below_transition: Option<f64>,
}
