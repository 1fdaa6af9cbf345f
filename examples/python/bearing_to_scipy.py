"""A gearwhirl bearing solution handed to numpy and scipy.

    python examples/python/bearing_to_scipy.py

1. The pressure field of the finite journal bearing (preset journal-bearing) is integrated
   again with scipy (trapezoid rule) and compared with gearwhirl's film load.
2. The pressure is interpolated with a bicubic spline (scipy.interpolate).
3. The eight stiffness and damping coefficients give the linear stability of a rigid rotor
   carried by the bearing (scipy.linalg eigenvalues): growth rates and whirl frequency.
GEARWHIRL_EXAMPLE_QUICK=1 is accepted (the bearing study is already quick).
"""

import numpy as np
from scipy import integrate, interpolate, linalg

import gearwhirl as gw

b = gw.bearing("journal-bearing")
p = b["pressure"]
theta = np.radians(p["theta_deg"])  # (n_theta,)
z = p["z_m"]  # (n_axial,): one half of the length (the field is symmetric about mid-plane)
pressure = p["pressure_pa"]  # (n_theta, n_axial)
radius = gw.keys("journal-bearing")["bearing.radius_m"]

# 1. Film force from the field: F = -∫∫ p (cos θ, sin θ) R dθ dz, both halves of the length.
# Close the grid: p = 0 at the bearing's edge z = L/2, and the angle wraps around.
half_length = b["length_to_diameter"] * radius
z_closed = np.append(z, half_length)
p_closed = np.hstack([pressure, np.zeros((len(theta), 1))])
theta = np.append(theta, theta[0] + 2 * np.pi)
p_closed = np.vstack([p_closed, p_closed[:1]])
half = integrate.trapezoid(p_closed, z_closed, axis=1)  # per unit angle
fx = -2 * radius * integrate.trapezoid(half * np.cos(theta), theta)
fy = -2 * radius * integrate.trapezoid(half * np.sin(theta), theta)
load = np.hypot(fx, fy)
print(f"film load: gearwhirl {b['film_load_n']:.6g} N, scipy trapezoid on its field {load:.6g} N "
      f"(ratio {load / b['film_load_n']:.6f})")

# 2. A smooth interpolant of the field.
spline = interpolate.RectBivariateSpline(theta[:-1], z, pressure)
t_peak = np.radians(b["max_pressure_angle_deg"])
print(f"peak pressure: gearwhirl {b['max_pressure_pa']:.6g} Pa, spline at its angle on the "
      f"mid-plane {spline(t_peak, z[0])[0, 0]:.6g} Pa")

# 3. A rigid rotor of mass m = W / g on this bearing: m q'' + C q' + K q = 0.
K, C = b["stiffness"], b["damping"]
m = b["load_n"] / 9.81
A = np.block([[np.zeros((2, 2)), np.eye(2)], [-K / m, -C / m]])
eig = linalg.eigvals(A)
omega = b["speed_rpm"] * 2 * np.pi / 60
whirl = eig[np.argmax(eig.real)]
print("eigenvalues (1/s):", np.array2string(eig, precision=4))
print(f"least damped mode: growth {whirl.real:.4g} 1/s, whirl ratio "
      f"{abs(whirl.imag) / omega:.4f} of the running speed -> "
      f"{'unstable' if whirl.real > 0 else 'stable'}")
