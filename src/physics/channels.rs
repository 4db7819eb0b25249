//! The 26 trace channels of docs/model.md Sec. 12 in file order, with their header names and the one
//! place where SI values become file units (rad -> deg, rad/s -> deg/s) and back.
//!
//! Other stages (comparison against reference series, plots) should look channels up here rather
//! than repeat the names or the conversions.

use std::fmt;

use super::sample::Sample;

/// The header line of a trace CSV (docs/model.md Sec. 12), without line terminator.
pub const CSV_HEADER: &str = "t_s,x0_m,y0_m,z0_m,phi_deg,theta_deg,psi_deg,u_mps,v_mps,w_mps,\
p_degps,q_degps,r_degps,delta1_deg,delta2_deg,delta3_deg,delta4_deg,deltab_deg,n_rpm,V_mps,\
dr_deg,ds_deg,beta_deg,J,T_N,Q_Nm";

/// How a channel's SI value maps to its file unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Written as stored (m, m/s, s, rpm, N, N m, dimensionless).
    Identity,
    /// rad -> deg, or rad/s -> deg/s.
    Degrees,
}

/// One trace channel: its header name and how to read/write it on a [`Sample`].
#[derive(Clone, Copy)]
pub struct Channel {
    /// Header name, carrying the file unit (`psi_deg`, `T_N`).
    pub name: &'static str,
    /// SI -> file unit conversion.
    pub scale: Scale,
    /// What the channel is, with its file unit in brackets.
    pub description: &'static str,
    get: fn(&Sample) -> f64,
    set: fn(&mut Sample, f64),
}

impl fmt::Debug for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Channel")
            .field("name", &self.name)
            .field("scale", &self.scale)
            .field("description", &self.description)
            .finish()
    }
}

impl Channel {
    /// The channel's value in SI units (rad, rad/s, ...), as stored in the sample.
    pub fn si(&self, s: &Sample) -> f64 {
        (self.get)(s)
    }

    /// The channel's value in file units (deg, deg/s, ...).
    pub fn value(&self, s: &Sample) -> f64 {
        let x = (self.get)(s);
        match self.scale {
            Scale::Identity => x,
            Scale::Degrees => x.to_degrees(),
        }
    }

    /// Store `v`, given in file units, into the sample (converted to SI).
    pub fn set_value(&self, s: &mut Sample, v: f64) {
        let x = match self.scale {
            Scale::Identity => v,
            Scale::Degrees => v.to_radians(),
        };
        (self.set)(s, x)
    }

    /// The channel with this header name.
    pub fn by_name(name: &str) -> Option<&'static Channel> {
        CHANNELS.iter().find(|c| c.name == name)
    }
}

macro_rules! channel {
    ($name:literal, $scale:ident, $desc:literal, $($field:tt)+) => {
        Channel {
            name: $name,
            scale: Scale::$scale,
            description: $desc,
            get: |s| s.$($field)+,
            set: |s, v| s.$($field)+ = v,
        }
    };
}

const TABLE: [Channel; 26] = [
    channel!("t_s", Identity, "time [s]", t),
    channel!("x0_m", Identity, "earth-fixed position x0, north [m]", x0),
    channel!("y0_m", Identity, "earth-fixed position y0, east [m]", y0),
    channel!("z0_m", Identity, "earth-fixed position z0, depth [m]", z0),
    channel!("phi_deg", Degrees, "roll angle phi [deg]", phi),
    channel!("theta_deg", Degrees, "pitch angle theta [deg]", theta),
    channel!("psi_deg", Degrees, "heading angle psi [deg]", psi),
    channel!("u_mps", Identity, "surge velocity u [m/s]", u),
    channel!("v_mps", Identity, "sway velocity v [m/s]", v),
    channel!("w_mps", Identity, "heave velocity w [m/s]", w),
    channel!("p_degps", Degrees, "roll rate p [deg/s]", p),
    channel!("q_degps", Degrees, "pitch rate q [deg/s]", q),
    channel!("r_degps", Degrees, "yaw rate r [deg/s]", r),
    channel!(
        "delta1_deg",
        Degrees,
        "stern plane 1 deflection [deg]",
        delta[0]
    ),
    channel!(
        "delta2_deg",
        Degrees,
        "stern plane 2 deflection [deg]",
        delta[1]
    ),
    channel!(
        "delta3_deg",
        Degrees,
        "stern plane 3 deflection [deg]",
        delta[2]
    ),
    channel!(
        "delta4_deg",
        Degrees,
        "stern plane 4 deflection [deg]",
        delta[3]
    ),
    channel!("deltab_deg", Degrees, "bow plane deflection [deg]", delta_b),
    channel!("n_rpm", Identity, "propeller speed n [rpm]", n),
    channel!("V_mps", Identity, "total speed V [m/s]", speed),
    channel!("dr_deg", Degrees, "mixed rudder angle delta_r [deg]", dr),
    channel!(
        "ds_deg",
        Degrees,
        "mixed stern-plane angle delta_s [deg]",
        ds
    ),
    channel!("beta_deg", Degrees, "drift angle beta [deg]", beta),
    channel!("J", Identity, "propeller advance ratio J [-]", j),
    channel!("T_N", Identity, "propeller thrust T [N]", thrust),
    channel!("Q_Nm", Identity, "propeller torque Q [N m]", torque),
];

/// All channels in CSV column order.
pub static CHANNELS: [Channel; 26] = TABLE;

/// The position of the channel named `name` in [`CHANNELS`]; in a constant, an unknown name is a
/// compile error.
pub const fn channel_index(name: &str) -> usize {
    let mut i = 0;
    while i < TABLE.len() {
        if str_eq(TABLE[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("unknown trace channel name")
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Formats an `f64` so that parsing the text gives back the same bits: the shortest digit string
/// that round-trips, positional for moderate magnitudes (`0.5`, `-0`, `49.8756`) and scientific
/// otherwise (`2.5e-7`, `1.5e20`) so tiny or huge values stay short. `NaN`, `inf`, `-inf` for
/// non-finite values (Rust's `f64::from_str` reads them back). Deterministic.
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

/// The scratch space of [`Num::text`]: the digit generator's buffer and room for the text with
/// its exponent rewritten.
#[derive(Default)]
pub struct NumBuffer {
    digits: zmij::Buffer,
    text: [u8; 24],
}

impl NumBuffer {
    pub fn new() -> Self {
        Self::default()
    }
}

impl std::fmt::Debug for NumBuffer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("NumBuffer")
    }
}

impl Num {
    /// The text of the number, formatted in `buf` (or a constant for NaN and infinities).
    ///
    /// The layout is that of the ryu crate's `format_finite` without a trailing `.0`: positional
    /// for 1e-5 <= |x| < 1e16, otherwise one digit, the rest after a point, `e` and the exponent
    /// without `+` or leading zeros (`1.5e20`, `2.5e-7`). The digits come from the zmij crate
    /// (the same shortest round-trip digits as ryu and Rust's `{}`, about 2.5x faster than ryu
    /// here; float formatting dominates writing large campaigns), whose only difference in
    /// layout is the `+` of a positive exponent (`1.5e+20`), removed here.
    pub fn text(self, buf: &mut NumBuffer) -> &str {
        let x = self.0;
        if x.is_nan() {
            return "NaN";
        }
        if x.is_infinite() {
            return if x > 0.0 { "inf" } else { "-inf" };
        }
        let text = buf.digits.format_finite(x);
        // A positive exponent has at most three digits: its `e+` is within the last five bytes.
        let tail = text.len().saturating_sub(5);
        if let Some(plus) = text.as_bytes()[tail..].iter().position(|b| *b == b'+') {
            let plus = tail + plus;
            let bytes = text.as_bytes();
            let n = bytes.len() - 1;
            buf.text[..plus].copy_from_slice(&bytes[..plus]);
            buf.text[plus..n].copy_from_slice(&bytes[plus + 1..]);
            // The bytes are ASCII digits, signs, `.` and `e`, copied from a `str`.
            return std::str::from_utf8(&buf.text[..n]).unwrap_or("NaN");
        }
        text.strip_suffix(".0").unwrap_or(text)
    }

    /// Append the text to `out` without going through `fmt` (the CSV writer's hot path).
    pub fn push_to(self, buf: &mut NumBuffer, out: &mut Vec<u8>) {
        out.extend_from_slice(self.text(buf).as_bytes());
    }
}

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.text(&mut NumBuffer::new()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_the_header_exactly() {
        let joined: Vec<&str> = CHANNELS.iter().map(|c| c.name).collect();
        assert_eq!(joined.join(","), CSV_HEADER);
        assert_eq!(
            CSV_HEADER,
            "t_s,x0_m,y0_m,z0_m,phi_deg,theta_deg,psi_deg,u_mps,v_mps,w_mps,p_degps,q_degps,\
             r_degps,delta1_deg,delta2_deg,delta3_deg,delta4_deg,deltab_deg,n_rpm,V_mps,dr_deg,\
             ds_deg,beta_deg,J,T_N,Q_Nm"
        );
    }

    /// Each channel reads and writes its own field: setting channel i to a distinct value and
    /// reading every channel back sees exactly that value in channel i only.
    #[test]
    fn every_channel_maps_to_a_distinct_field() {
        for (i, c) in CHANNELS.iter().enumerate() {
            let mut s = Sample::default();
            c.set_value(&mut s, 2.0);
            for (k, other) in CHANNELS.iter().enumerate() {
                let expect = if k == i { 2.0 } else { 0.0 };
                approx::assert_relative_eq!(other.value(&s), expect, max_relative = 1e-15);
            }
        }
    }

    #[test]
    fn angles_and_rates_convert_to_degrees() {
        let s = Sample {
            psi: std::f64::consts::FRAC_PI_2,
            r: std::f64::consts::PI,
            delta: [0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_4],
            n: 60.0,
            ..Sample::default()
        };
        let get = |name| Channel::by_name(name).map(|c| c.value(&s));
        assert_eq!(get("psi_deg"), Some(90.0));
        assert_eq!(get("r_degps"), Some(180.0));
        assert_eq!(get("delta4_deg"), Some(-45.0));
        assert_eq!(get("n_rpm"), Some(60.0));
        assert!(Channel::by_name("psi").is_none());
        assert_eq!(channel_index("t_s"), 0);
        assert_eq!(channel_index("Q_Nm"), 25);
        for c in &CHANNELS {
            let unit = c.name.rsplit('_').next().unwrap_or_default();
            assert!(c.description.ends_with(']'), "{}", c.name);
            if c.scale == Scale::Degrees {
                assert!(unit.starts_with("deg"), "{}", c.name);
            }
        }
        let degree_channels = CHANNELS
            .iter()
            .filter(|c| c.scale == Scale::Degrees)
            .count();
        assert_eq!(degree_channels, 14);
    }

    #[test]
    fn numbers_round_trip_bit_for_bit() {
        let cases = [
            0.0,
            -0.0,
            0.5,
            1.0 / 3.0,
            49.8756,
            -2.49752e-05,
            1e-5,
            9.999999999999999e-6,
            1e16,
            123456789.123,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for x in cases {
            let text = Num(x).to_string();
            let back: f64 = text.parse().expect("parse");
            assert_eq!(back.to_bits(), x.to_bits(), "{x:?} -> {text}");
            assert!(text.len() <= 24, "{text}");
        }
        assert_eq!(Num(0.5).to_string(), "0.5");
        assert_eq!(Num(-0.0).to_string(), "-0");
        assert_eq!(Num(200.0).to_string(), "200");
        assert_eq!(Num(2.5e-7).to_string(), "2.5e-7");
        assert_eq!(Num(1.5e20).to_string(), "1.5e20");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert!(
            Num(f64::NAN)
                .to_string()
                .parse::<f64>()
                .is_ok_and(f64::is_nan)
        );
    }

    /// The text is byte for byte that of the ryu crate's shortest round-trip layout (without a
    /// trailing `.0`), which the CSV traces have always had, over random bit patterns, random
    /// values of every magnitude, and the edges of the positional range.
    #[test]
    fn num_text_is_the_ryu_layout_byte_for_byte() {
        let mut ours = NumBuffer::new();
        let mut ryu = ryu::Buffer::new();
        let mut check = |x: f64| {
            let expected = ryu.format_finite(x);
            let expected = expected.strip_suffix(".0").unwrap_or(expected);
            assert_eq!(Num(x).text(&mut ours), expected, "{x:e}");
            assert_eq!(
                Num(x).text(&mut ours).parse::<f64>().unwrap().to_bits(),
                x.to_bits()
            );
        };
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1e15,
            1e16,
            1e17,
            9.999999999999998e15,
            1e-5,
            9.99999e-6,
            1e-4,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            1e100,
            1e-100,
            1e308,
            123456789012345680.0,
            2.5e-7,
            1.5e20,
        ] {
            check(x);
        }
        let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
        for i in 0..200_000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let x = match i % 3 {
                0 => f64::from_bits(seed),
                1 => (seed as f64 / u64::MAX as f64 - 0.5) * 10f64.powi(i % 60 - 30),
                _ => (seed % 100_000) as f64 * 10f64.powi(i % 40 - 20),
            };
            if x.is_finite() {
                check(x);
            }
        }
    }
}
