//! The enumeration types of the controller's switches, declared once: their item numbers
//! (1, 2, ... in this order), names and descriptions all come from these lists.

use control::{Compensation, FaultKnowledge, Mode, YawMode};
use fmi2_export::table::Enumeration;

/// `allocator`: the control allocation method.
pub static ALLOCATOR: Enumeration<Mode> = Enumeration::new(
    "AllocatorMode",
    "Control allocation method",
    &[
        (
            Mode::Pinv,
            "pinv",
            "Pseudo-inverse, eq (25)-(26), thrust clipped to [0, f_max]",
        ),
        (
            Mode::Qp,
            "qp",
            "Clarabel second-order-cone programme with thrust limits and known faults",
        ),
    ],
);

/// `compensation`: how the estimated faults are compensated.
pub static COMPENSATION: Enumeration<Compensation> = Enumeration::new(
    "Compensation",
    "How the estimated faults are compensated",
    &[
        (
            Compensation::None,
            "none",
            "No compensation: the allocator realises U",
        ),
        (
            Compensation::Force,
            "force",
            "Eq (24): F_des = U - D, fault-free allocation",
        ),
        (
            Compensation::Actuator,
            "actuator",
            "F_des = U, the allocator corrects each propeller for its known and estimated faults",
        ),
    ],
);

/// `yaw_mode`: how the commanded yaw is chosen.
pub static YAW_MODE: Enumeration<YawMode> = Enumeration::new(
    "YawMode",
    "How the commanded yaw is chosen (section 4.2.1)",
    &[
        (YawMode::Fixed, "fixed", "psi_c is the setpoint's yaw"),
        (
            YawMode::TowardTarget,
            "toward_target",
            "psi_c = atan2(y_c - y, x_c - x), kept within 1 m of the target",
        ),
        (
            YawMode::Reconfigure,
            "reconfigure",
            "psi_c while the steady demand is attainable there with margin; otherwise the heading where the demand has the most room, rate-limited (see attainable_margin, reconfigured)",
        ),
    ],
);

/// `fault_knowledge`: where the controller's knowledge of the faults comes from.
pub static FAULT_KNOWLEDGE: Enumeration<FaultKnowledge> = Enumeration::new(
    "FaultKnowledge",
    "Where the controller's knowledge of the faults comes from",
    &[
        (
            FaultKnowledge::Told,
            "told",
            "Told through the fault.e, fault.stuck and fault.mu_stuck inputs; thrust offsets from the paper's observer (eq 18-21)",
        ),
        (
            FaultKnowledge::Estimated,
            "estimated",
            "Estimated by the fault identifier (offsets, losses, stuck angles, wind); no fault input is read",
        ),
    ],
);
