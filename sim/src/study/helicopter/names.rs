//! The names the helicopter studies expect in their model (those of `models/calibre3.mdl`):
//! parameters, coordinates, speeds and outputs. A model that lacks one is reported by
//! name instead of being analysed.

/// Main rotor speed parameter (rad/s).
pub const OMEGA: &str = "Omega";
/// Tail rotor speed parameter (rad/s).
pub const OMEGA_T: &str = "Omega_t";
/// Mass of the first main blade (kg).
pub const MB: &str = "Mb";
/// Mass of the second main blade (kg): the imbalance.
pub const MB2: &str = "Mb2";
/// Whether the helicopter stands on its skids with gravity on (1) or is free (0).
pub const SUPPORT: &str = "support";
/// Whether the flight controller holds the fuselage's attitude (1) or not (0).
pub const CTRL: &str = "ctrl";
/// The attitude loop's closed-loop natural frequency (rad/s).
pub const W_CTRL: &str = "w_c";
/// The scale of the rotor's aerodynamic damping (0: no air).
pub const AERO: &str = "aero";
/// Horizontal stiffness of each skid contact (N/m).
pub const K_SUPPORT_HORIZONTAL: &str = "k_gh";
/// Vertical stiffness of each skid contact (N/m).
pub const K_SUPPORT_VERTICAL: &str = "k_gz";
/// Fuselage roll inertia (kg m^2).
pub const IXX_F: &str = "Ixx_f";
/// The fuselage's position coordinates (free joint translations).
pub const FUSELAGE_POSITION: [&str; 3] = ["fuselage_x", "fuselage_y", "fuselage_z"];
/// The fuselage's velocity speeds (inertial components).
pub const FUSELAGE_SPEEDS: [&str; 3] = ["fuselage_vx", "fuselage_vy", "fuselage_vz"];
/// Outputs: the normal force of each skid contact (N), front left, front right, rear
/// left, rear right.
pub const CONTACT_NORMALS: [&str; 4] = ["normal_fl", "normal_fr", "normal_rl", "normal_rr"];
/// Outputs: the height of each skid contact above the ground (m), in the same order.
pub const CONTACT_UPLIFTS: [&str; 4] = ["uplift_fl", "uplift_fr", "uplift_rl", "uplift_rr"];
/// Fuselage yaw, pitch, roll (3-2-1 angles).
pub const ANGLES: [&str; 3] = ["fuselage_yaw", "fuselage_pitch", "fuselage_roll"];
/// Main blade angles: lag 1, lag 2, flap 1, flap 2, feather 1, feather 2.
pub const BLADE_ANGLES: [&str; 6] = ["xi1", "xi2", "beta1", "beta2", "theta1", "theta2"];
/// Outputs: inertial position of the fuselage mass centre.
pub const CM_POSITION: [&str; 3] = ["x_f", "y_f", "z_f"];
/// Outputs: inertial acceleration of the fuselage mass centre.
pub const CM_ACCELERATION: [&str; 3] = ["ax_f", "ay_f", "az_f"];
/// Outputs: inertial position of the camera mount point.
pub const CAMERA_POSITION: [&str; 3] = ["x_cam", "y_cam", "z_cam"];
/// Outputs: inertial acceleration of the camera mount point.
pub const CAMERA_ACCELERATION: [&str; 3] = ["ax_cam", "ay_cam", "az_cam"];

/// Rotor parameters used by the closed-form blade frequencies: hinge offsets, blade
/// length and chord, hinge springs.
pub mod rotor {
    /// Feather hinge distance from the hub centre (m).
    pub const D: &str = "d";
    /// Lag (and flap) hinge distance from the feather hinge (m).
    pub const E: &str = "e";
    /// Blade length (m).
    pub const L: &str = "l";
    /// Blade chord (m).
    pub const CHORD: &str = "c_b";
    /// Lag hinge spring (N m/rad).
    pub const K_LAG: &str = "k_lag";
    /// Flap hinge spring (N m/rad).
    pub const K_FLAP: &str = "k_flap";
    /// Lag hinge damper (N m s/rad).
    pub const C_LAG: &str = "c_lag";
    /// Pitch link stiffness (N m/rad).
    pub const K_PITCH: &str = "k_pitch";
    /// Blade grip inertia (kg m^2).
    pub const I_GRIP: &str = "I_g";
}
