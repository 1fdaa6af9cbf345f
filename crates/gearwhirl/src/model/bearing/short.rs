//! Stand-in.
/// Capone force (tuned form).
#[inline(always)]
pub fn capone_force(x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
    let bx = x - 2.0 * yd;
    let by = y + 2.0 * xd;
    let rho2 = bx * bx + by * by;
    let r2 = 1.0 - x * x - y * y;
    let rn = rho2.sqrt();
    let sr = r2.sqrt();
    if rn <= 0.0 {
        return [0.0, 0.0];
    }
    let w = x * by - y * bx;
    let u = -(x * bx + y * by);
    let ir2 = 1.0 / r2;
    let gq = 2.0 / sr * (std::f64::consts::FRAC_PI_2 + (w / (rn * sr)).atan());
    let a = 3.0 * (2.0 * rn + w * gq) * ir2;
    let b = 2.0 * u * rn / (rho2 - u * u);
    [
        -(x * a + by * gq + bx * b) * ir2,
        -(y * a - bx * gq + by * b) * ir2,
    ]
}
