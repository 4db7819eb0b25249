//! The dimensionless ("prime") hydrodynamic coefficients of Tables E.1-E.2, one field per data-set
//! key (docs/vessel-format.md Sec. 3.5). Field `x_udot` holds key `X_udot`, and so on; every coefficient is
//! optional in the file and defaults to 0.
//!
//! The list of keys is written once, in [`for_each_coefficient!`](crate::for_each_coefficient), so
//! that the struct, the key table used by the loader (unknown-key check, nearest-name suggestion)
//! and access by name (discrepancy localisation scales single coefficients) cannot drift apart.

/// Calls `$m!` with the full list of `field => "Key"` pairs, in the order of docs/vessel-format.md Sec. 3.5.
#[macro_export]
macro_rules! for_each_coefficient {
    ($m:ident) => {
        $m! {
            x_udot => "X_udot",
            x_rp => "X_rp",
            x_qq => "X_qq",
            x_qabsq => "X_qabsq",
            x_rr => "X_rr",
            x_vr => "X_vr",
            x_uu => "X_uu",
            x_vv => "X_vv",
            x_ww => "X_ww",
            x_wabsw => "X_wabsw",
            x_wq => "X_wq",
            x_wabsq => "X_wabsq",
            x_drdr => "X_drdr",
            x_drdr_eta => "X_drdr_eta",
            x_ds => "X_ds",
            x_dsds => "X_dsds",
            x_dsds_eta => "X_dsds_eta",
            x_db => "X_db",
            x_dbdb => "X_dbdb",
            x_rrxi => "X_rrxi",
            x_vvxi => "X_vvxi",
            y_pdot => "Y_pdot",
            y_rdot => "Y_rdot",
            y_vdot => "Y_vdot",
            y_p => "Y_p",
            y_pq => "Y_pq",
            y_wp => "Y_wp",
            y_r => "Y_r",
            y_rabsr => "Y_rabsr",
            y_vabsr => "Y_vabsr",
            y_absvr => "Y_absvr",
            y_wr => "Y_wr",
            y_v => "Y_v",
            y_vabsv_r => "Y_vabsv_R",
            y_vw => "Y_vw",
            y_dr => "Y_dr",
            y_drabsdr => "Y_drabsdr",
            y_dr_eta => "Y_dr_eta",
            y_absrdr => "Y_absrdr",
            y_star => "Y_star",
            y_rxi => "Y_rxi",
            y_vxi => "Y_vxi",
            z_qdot => "Z_qdot",
            z_wdot => "Z_wdot",
            z_vp => "Z_vp",
            z_q => "Z_q",
            z_qabsq => "Z_qabsq",
            z_rr => "Z_rr",
            z_vr => "Z_vr",
            z_vv => "Z_vv",
            z_vw => "Z_vw",
            z_w => "Z_w",
            z_absw => "Z_absw",
            z_ww => "Z_ww",
            z_wabsw_r => "Z_wabsw_R",
            z_wabsq => "Z_wabsq",
            z_wq => "Z_wq",
            z_ds => "Z_ds",
            z_dsabsds => "Z_dsabsds",
            z_ds_eta => "Z_ds_eta",
            z_absqds => "Z_absqds",
            z_db => "Z_db",
            z_dbabsdb => "Z_dbabsdb",
            z_star => "Z_star",
            z_rrxi => "Z_rrxi",
            z_vvxi => "Z_vvxi",
            z_xi => "Z_xi",
            z_xiabstheta => "Z_xiabstheta",
            k_pdot => "K_pdot",
            k_rdot => "K_rdot",
            k_vdot => "K_vdot",
            k_p => "K_p",
            k_pabsp => "K_pabsp",
            k_qr => "K_qr",
            k_i => "K_i",
            k_wp => "K_wp",
            k_r => "K_r",
            k_rabsr => "K_rabsr",
            k_v => "K_v",
            k_vabsv => "K_vabsv",
            k_dr1 => "K_dr1",
            k_dr2 => "K_dr2",
            k_dr3 => "K_dr3",
            k_dr4 => "K_dr4",
            k_dr1absdr1 => "K_dr1absdr1",
            k_dr2absdr2 => "K_dr2absdr2",
            k_dr3absdr3 => "K_dr3absdr3",
            k_dr4absdr4 => "K_dr4absdr4",
            k_4s => "K_4S",
            k_8s => "K_8S",
            k_star => "K_star",
            m_qdot => "M_qdot",
            m_wdot => "M_wdot",
            m_rp => "M_rp",
            m_q => "M_q",
            m_qabsq => "M_qabsq",
            m_wq => "M_wq",
            m_wabsq => "M_wabsq",
            m_rr => "M_rr",
            m_vr => "M_vr",
            m_vv => "M_vv",
            m_vw => "M_vw",
            m_w => "M_w",
            m_absw => "M_absw",
            m_ww => "M_ww",
            m_wabsw_r => "M_wabsw_R",
            m_ds => "M_ds",
            m_dsabsds => "M_dsabsds",
            m_ds_eta => "M_ds_eta",
            m_absqds => "M_absqds",
            m_db => "M_db",
            m_dbabsdb => "M_dbabsdb",
            m_star => "M_star",
            m_rrxi => "M_rrxi",
            m_vvxi => "M_vvxi",
            m_xi => "M_xi",
            m_xiabseta => "M_xiabseta",
            m_xieta => "M_xieta",
            n_pdot => "N_pdot",
            n_rdot => "N_rdot",
            n_vdot => "N_vdot",
            n_p => "N_p",
            n_pq => "N_pq",
            n_r => "N_r",
            n_rabsr => "N_rabsr",
            n_vabsr => "N_vabsr",
            n_absvr => "N_absvr",
            n_wr => "N_wr",
            n_v => "N_v",
            n_vabsv_r => "N_vabsv_R",
            n_vw => "N_vw",
            n_dr => "N_dr",
            n_drabsdr => "N_drabsdr",
            n_dr_eta => "N_dr_eta",
            n_absrdr => "N_absrdr",
            n_star => "N_star",
            n_rxi => "N_rxi",
            n_vxi => "N_vxi",
        }
    };
}

macro_rules! define_coefficients {
    ($($field:ident => $key:literal,)*) => {
        /// Hydrodynamic prime coefficients (dimensionless), as read from the data file.
        #[derive(Debug, Clone, Default, PartialEq)]
        pub struct Coefficients {
            $(
                #[doc = concat!("`", $key, "`")]
                pub $field: f64,
            )*
        }

        /// Every coefficient key of the data-set format, in file order.
        pub const COEFFICIENT_KEYS: &[&str] = &[$($key,)*];

        impl Coefficients {
            /// The value of the coefficient with data-set key `key` (e.g. `"X_udot"`).
            pub fn get(&self, key: &str) -> Option<f64> {
                match key {
                    $($key => Some(self.$field),)*
                    _ => None,
                }
            }

            /// A mutable reference to the coefficient with data-set key `key`.
            pub fn get_mut(&mut self, key: &str) -> Option<&mut f64> {
                match key {
                    $($key => Some(&mut self.$field),)*
                    _ => None,
                }
            }
        }
    };
}

for_each_coefficient!(define_coefficients);

/// Keys that are read and validated but do not enter the model (docs/model.md Sec. 4.7).
pub const UNUSED_KEYS: &[&str] = &[
    "X_rrxi",
    "X_vvxi",
    "Y_rxi",
    "Y_vxi",
    "Z_rrxi",
    "Z_vvxi",
    "Z_xi",
    "Z_xiabstheta",
    "M_rrxi",
    "M_vvxi",
    "M_xi",
    "M_xiabseta",
    "M_xieta",
    "N_rxi",
    "N_vxi",
    "K_4S",
    "K_8S",
    "N_vw",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_table_has_every_coefficient_once() {
        assert_eq!(COEFFICIENT_KEYS.len(), 138);
        let mut sorted = COEFFICIENT_KEYS.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 138);
        for k in UNUSED_KEYS {
            assert!(COEFFICIENT_KEYS.contains(k), "{k}");
        }
    }

    #[test]
    fn access_by_key_reaches_the_field() {
        let mut c = Coefficients::default();
        *c.get_mut("M_wabsw_R").unwrap() = -0.0036253;
        assert_eq!(c.m_wabsw_r, -0.0036253);
        assert_eq!(c.get("M_wabsw_R"), Some(-0.0036253));
        assert_eq!(c.get("M_wabsw"), None);
    }
}
