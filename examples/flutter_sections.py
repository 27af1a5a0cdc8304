"""The typical sections of the flutter studies (docs/flutter/README.md), shared by the examples."""

import math

from ldvm_cosim.structure import SectionParameters

# Lee, Price & Wong (1999): mu = 100, a = -0.5, x_alpha = 0.25, r_alpha = 0.5, omega_bar = 0.2, undamped
LPW = SectionParameters(mu=100.0, a=-0.5, x_alpha=0.25, r_alpha2=0.25, omega_h=0.2)

# NACA Report 685-type wing-aileron: kappa = 0.25, a = -0.4, c = 0.6, x_alpha = 0.2, r_alpha^2 = 0.25,
# x_beta = 0, r_beta^2 = 0.0012, omega_h/omega_alpha = 0.25, omega_beta = omega_h sqrt(1.5)
NACA685 = SectionParameters.from_kappa(0.25, a=-0.4, x_alpha=0.2, r_alpha2=0.25, omega_h=0.25, c=0.6,
                                       x_beta=0.0, r_beta2=0.0012, omega_beta=0.25 * math.sqrt(1.5))
NACA685_2DOF = NACA685.without_flap()

# The limit-cycle section: flat plate, pivot 0.35c (a = -0.3), mu = 20, x_alpha = 0.05, r_alpha^2 = 0.25,
# omega_h = omega_alpha, undamped
LCO = SectionParameters(mu=20.0, a=-0.3, x_alpha=0.05, r_alpha2=0.25, omega_h=1.0)

SECTIONS = {"lpw": LPW, "naca685": NACA685, "naca685-2dof": NACA685_2DOF, "lco": LCO}
