"""spart: kinematics, dynamics and control of spacecraft-manipulator systems.

The C++ library (header-only, allocation-free) for runtime-sized models in float64. The
argument names and order follow the C++ API (R0, r0, qm, u0, um, ...), so docs/*.md read for
both; docs/python.md is the guide to this package, `spart.compat` has SPART's MATLAB names.

    import spart
    model = spart.Model.from_urdf("arm.urdf")
    data = spart.Data(model)
    spart.update_kinematics(model, data, R0, r0, qm, u0, um)
    u0dot, umdot = spart.forward_dynamics(model, data, tau0, taum)
"""

from ._spart import *  # noqa: F401,F403
from ._spart import ModelError, DynamicsError, ModelWarning, __version__  # noqa: F401
