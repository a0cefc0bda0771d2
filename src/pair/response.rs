//! Simulation output: uniformly sampled time histories, impacts and solver statistics.
//!
//! The output columns are declared once, in the `columns!` invocation below: the fields of
//! [`Sample`], the columns of [`Response`] and their accessors, and the CSV layout
//! ([`CSV_HEADER`], one row per sample) all follow from it, in its order.

use super::npy::NpyField;
use crate::geometry::Flank;
use crate::ode::Stats;

/// Which flanks are in contact at an instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ContactState {
    /// Free flight inside the backlash.
    #[default]
    Free,
    /// Only the drive flank (forward contact).
    Drive,
    /// Only the coast flank (backward contact).
    Coast,
    /// Both flanks at once (possible only with large lateral motion).
    Both,
}

impl ContactState {
    /// The state for "drive engaged" and "coast engaged".
    pub fn from_flags(drive: bool, coast: bool) -> Self {
        match (drive, coast) {
            (false, false) => ContactState::Free,
            (true, false) => ContactState::Drive,
            (false, true) => ContactState::Coast,
            (true, true) => ContactState::Both,
        }
    }

    /// Integer code used in CSV files: 0 free, 1 drive, -1 coast, 2 both.
    pub fn code(self) -> i8 {
        match self {
            ContactState::Free => 0,
            ContactState::Drive => 1,
            ContactState::Coast => -1,
            ContactState::Both => 2,
        }
    }

    /// Whether `flank` is engaged.
    pub fn engages(self, flank: Flank) -> bool {
        matches!(
            (self, flank),
            (ContactState::Drive | ContactState::Both, Flank::Drive)
                | (ContactState::Coast | ContactState::Both, Flank::Coast)
        )
    }
}

/// A tooth impact: the onset of contact on one flank.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Impact {
    /// Time of contact onset \[s\], located on the integrator's dense output.
    pub t: f64,
    /// The flank that closed.
    pub flank: Flank,
    /// Gap rate `d(delta)/dt` at onset \[m/s\]: positive on the drive flank, negative on the
    /// coast flank.
    pub velocity: f64,
}

impl Impact {
    /// An impact on `flank` at time `t` \[s\] with gap rate `velocity` \[m/s\].
    pub fn new(t: f64, flank: Flank, velocity: f64) -> Self {
        Impact { t, flank, velocity }
    }
}

/// A value of one output column: how it is written to CSV.
#[cfg(feature = "csv")]
trait Cell: Copy {
    /// Appends the value as CSV text to `out`, formatting floats in `ryu`.
    fn write_text(self, out: &mut Vec<u8>, ryu: &mut ryu::Buffer);
}

#[cfg(feature = "csv")]
impl Cell for f64 {
    #[inline]
    fn write_text(self, out: &mut Vec<u8>, ryu: &mut ryu::Buffer) {
        // `format` writes the shortest decimal that reads back to the same f64, and `NaN`,
        // `inf` and `-inf` for the non-finite values.
        out.extend_from_slice(ryu.format(self).as_bytes());
    }
}

#[cfg(feature = "csv")]
impl Cell for ContactState {
    #[inline]
    fn write_text(self, out: &mut Vec<u8>, _: &mut ryu::Buffer) {
        out.extend_from_slice(match self {
            ContactState::Free => b"0",
            ContactState::Drive => b"1",
            ContactState::Coast => b"-1",
            ContactState::Both => b"2",
        });
    }
}

/// A column's values as `f64`, if they are.
trait F64Column {
    fn as_f64(column: &[Self]) -> Option<&[f64]>
    where
        Self: Sized;
    /// Sets `self` from `value`; `false` if `value` is not one of `Self`'s.
    fn set_from(&mut self, value: f64) -> bool;
}

impl F64Column for f64 {
    fn as_f64(column: &[f64]) -> Option<&[f64]> {
        Some(column)
    }
    fn set_from(&mut self, value: f64) -> bool {
        *self = value;
        true
    }
}

impl F64Column for ContactState {
    fn as_f64(_: &[ContactState]) -> Option<&[f64]> {
        None
    }
    fn set_from(&mut self, value: f64) -> bool {
        let state = match value {
            0.0 => ContactState::Free,
            1.0 => ContactState::Drive,
            -1.0 => ContactState::Coast,
            2.0 => ContactState::Both,
            _ => return false,
        };
        *self = state;
        true
    }
}

/// A column value that can be checked for finiteness (an enum column always is).
trait Finite: Copy {
    fn finite(self) -> bool;
}

impl Finite for f64 {
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Finite for ContactState {
    #[inline]
    fn finite(self) -> bool {
        true
    }
}

/// Declares the output columns: `name: type, "doc"` each, in CSV order. The first column
/// is the time.
macro_rules! columns {
    ($first:ident : $fty:ty, $fdoc:literal; $($name:ident : $ty:ty, $doc:literal;)*) => {
        /// Everything recorded at one output time. Start from `Sample::default()` (all zero,
        /// [`ContactState::Free`]) to build one by hand.
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #[non_exhaustive]
        pub struct Sample {
            #[doc = $fdoc]
            pub $first: $fty,
            $(#[doc = $doc] pub $name: $ty,)*
        }

        /// The CSV header `Response::write_csv` writes (feature `csv`): the column names, in the order of
        /// [`Sample`]'s fields.
        pub const CSV_HEADER: &str = concat!(stringify!($first) $(, ",", stringify!($name))*);

        /// The names of the output columns, in CSV order.
        pub const COLUMN_NAMES: &[&str] = &[stringify!($first) $(, stringify!($name))*];

        /// The sample columns of a response, all of the same length.
        #[derive(Debug, Clone, Default, PartialEq)]
        struct Columns {
            $first: Vec<$fty>,
            $($name: Vec<$ty>,)*
        }

        impl Columns {
            fn with_capacity(n: usize) -> Self {
                Columns {
                    $first: Vec::with_capacity(n),
                    $($name: Vec::with_capacity(n),)*
                }
            }

            fn try_reserve(&mut self, n: usize) -> Result<(), std::collections::TryReserveError> {
                self.$first.try_reserve_exact(n)?;
                $(self.$name.try_reserve_exact(n)?;)*
                Ok(())
            }

            fn push(&mut self, s: &Sample) {
                self.$first.push(s.$first);
                $(self.$name.push(s.$name);)*
            }

            fn get(&self, i: usize) -> Sample {
                Sample {
                    $first: self.$first[i],
                    $($name: self.$name[i],)*
                }
            }

            fn len(&self) -> usize {
                self.$first.len()
            }
        }

        impl Sample {
            /// Sets the column named `name` (one of [`COLUMN_NAMES`]) to `value`, `contact`
            /// from its CSV code (0, 1, -1 or 2); returns `false`, leaving the sample as it
            /// was, for an unknown name or contact code. The inverse of
            /// [`Response::column`], for rebuilding a response from its columns.
            ///
            /// ```
            /// let mut s = geardyn::Sample::default();
            /// assert!(s.set("dte", 2e-5) && s.dte == 2e-5);
            /// assert!(s.set("contact", 1.0) && s.contact == geardyn::ContactState::Drive);
            /// assert!(!s.set("contact", 3.0) && !s.set("no_such_column", 0.0));
            /// ```
            pub fn set(&mut self, name: &str, value: f64) -> bool {
                match name {
                    stringify!($first) => F64Column::set_from(&mut self.$first, value),
                    $(stringify!($name) => F64Column::set_from(&mut self.$name, value),)*
                    _ => false,
                }
            }

            /// The name of the first column (in CSV order) holding NaN or an infinity,
            /// `None` if every value is finite.
            ///
            /// # Examples
            /// ```
            /// let mut s = geardyn::Sample::default();
            /// assert_eq!(s.first_non_finite(), None);
            /// s.force_drive = f64::INFINITY;
            /// assert_eq!(s.first_non_finite(), Some("force_drive"));
            /// ```
            #[inline]
            pub fn first_non_finite(&self) -> Option<&'static str> {
                if !Finite::finite(self.$first) {
                    return Some(stringify!($first));
                }
                $(
                    if !Finite::finite(self.$name) {
                        return Some(stringify!($name));
                    }
                )*
                None
            }

            /// The number of bytes one sample takes in a [`Response`]'s columns.
            pub const BYTES: usize = std::mem::size_of::<$fty>() $(+ std::mem::size_of::<$ty>())*;

        }

        impl Response {
            /// The column named `name` (one of [`COLUMN_NAMES`]) as `f64` values, or `None`
            /// for an unknown name and for `contact`, whose values are
            /// [`ContactState`]s ([`Response::contact`]). For callers that pick columns at
            /// run time, such as a scripting-language binding.
            ///
            /// ```
            /// let response = geardyn::GearPair::table1().simulate(&geardyn::Simulation::new(1e-3))?;
            /// assert_eq!(response.column("dte"), Some(response.dte()));
            /// assert_eq!(response.column("contact"), None);
            /// assert_eq!(response.column("no_such_column"), None);
            /// # Ok::<(), geardyn::Error>(())
            /// ```
            pub fn column(&self, name: &str) -> Option<&[f64]> {
                match name {
                    stringify!($first) => F64Column::as_f64(&self.columns.$first[..]),
                    $(stringify!($name) => F64Column::as_f64(&self.columns.$name[..]),)*
                    _ => None,
                }
            }

            /// The NumPy type string of every column, in column order.
            pub(crate) fn npy_descrs() -> Vec<&'static str> {
                vec![<$fty as NpyField>::DESCR $(, <$ty as NpyField>::DESCR)*]
            }

            /// Appends sample `i` as one CSV row (in the order of [`CSV_HEADER`], ended by
            /// a newline).
            #[cfg(feature = "csv")]
            #[inline]
            fn write_csv_row(&self, i: usize, out: &mut Vec<u8>, ryu: &mut ryu::Buffer) {
                self.columns.$first[i].write_text(out, ryu);
                $(
                    out.push(b',');
                    self.columns.$name[i].write_text(out, ryu);
                )*
                out.push(b'\n');
            }

            /// Appends sample `i` as one `.npy` record.
            #[inline]
            pub(crate) fn write_npy_record(&self, i: usize, out: &mut Vec<u8>) {
                self.columns.$first[i].write_le(out);
                $(self.columns.$name[i].write_le(out);)*
            }

            #[doc = concat!("Column `", stringify!($first), "`: ", $fdoc)]
            pub fn $first(&self) -> &[$fty] {
                &self.columns.$first
            }
            $(
                #[doc = concat!("Column `", stringify!($name), "`: ", $doc)]
                pub fn $name(&self) -> &[$ty] {
                    &self.columns.$name
                }
            )*
        }
    };
}

columns! {
    t: f64, "Time \\[s\\].";
    dte: f64, "Dynamic transmission error `delta_d` (paper eq. 13) \\[m\\].";
    dte_rate: f64, "Rate of the DTE \\[m/s\\].";
    theta_g: f64, "Gear angle \\[rad\\].";
    omega_g: f64, "Gear speed \\[rad/s\\].";
    x_p: f64, "Pinion displacement perpendicular to the drive line of action \\[m\\].";
    x_g: f64, "Gear displacement perpendicular to the drive line of action \\[m\\].";
    y_p: f64, "Pinion displacement along the drive line of action \\[m\\].";
    y_g: f64, "Gear displacement along the drive line of action \\[m\\].";
    force_drive: f64, "Signed normal force of the drive flank \\[N\\].";
    force_coast: f64, "Signed normal force of the coast flank \\[N\\].";
    k_drive: f64, "Drive-flank stiffness at this instant, in contact or not \\[N/m\\].";
    k_coast: f64, "Coast-flank stiffness at this instant, in contact or not \\[N/m\\].";
    contact: ContactState, "Contact state (CSV code: 0 free, 1 drive, -1 coast, 2 both).";
    drive_torque: f64, "Pinion drive torque \\[N m\\] (see `GearPair::drive_torque`).";
    theta_p: f64, "Pinion angle \\[rad\\].";
    omega_p: f64, "Pinion speed \\[rad/s\\].";
    gap_coast: f64, "The coast-flank gap `delta_c` \\[m\\].";
    alpha_g: f64, "Gear angular acceleration \\[rad/s^2\\].";
    bearing_force_pinion: f64, "Magnitude of the pinion's bearing force (spring and damper, x and y) \\[N\\].";
    bearing_force_gear: f64, "Magnitude of the gear's bearing force \\[N\\].";
}

/// A simulated response on a uniform time grid, from the integrator's dense output.
///
/// The sample columns (one accessor each, [`Response::dte`], [`Response::force_drive`],
/// ...) always have the same length, [`Response::len`]: a response grows one whole
/// [`Sample`] at a time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Response {
    columns: Columns,
    impacts: Vec<Impact>,
    stats: Stats,
    sample_rate: f64,
}

impl Response {
    /// An empty response on a grid of `sample_rate` \[Hz\].
    pub fn new(sample_rate: f64) -> Self {
        Response {
            sample_rate,
            ..Response::default()
        }
    }

    /// An empty response with room for `samples` samples.
    pub(crate) fn with_capacity(sample_rate: f64, samples: usize) -> Self {
        Response {
            columns: Columns::with_capacity(samples),
            sample_rate,
            ..Response::default()
        }
    }

    /// An empty response with room for `samples` samples, or `None` if the allocation
    /// fails (never an abort).
    pub(crate) fn try_with_capacity(sample_rate: f64, samples: usize) -> Option<Self> {
        let mut columns = Columns::default();
        columns.try_reserve(samples).ok()?;
        Some(Response {
            columns,
            sample_rate,
            ..Response::default()
        })
    }

    /// Appends one sample.
    pub fn push(&mut self, s: &Sample) {
        self.columns.push(s);
    }

    /// Appends one impact (impacts are kept in the order they are pushed).
    pub fn push_impact(&mut self, impact: Impact) {
        self.impacts.push(impact);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample `i`.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn sample(&self, i: usize) -> Sample {
        self.columns.get(i)
    }

    /// The samples in time order.
    pub fn samples(&self) -> impl ExactSizeIterator<Item = Sample> + '_ {
        (0..self.len()).map(|i| self.columns.get(i))
    }

    /// Every contact onset, in time order.
    pub fn impacts(&self) -> &[Impact] {
        &self.impacts
    }

    /// The impacts, to edit (they are a list of their own, not a sample column).
    pub fn impacts_mut(&mut self) -> &mut Vec<Impact> {
        &mut self.impacts
    }

    /// Impacts on one flank.
    pub fn impacts_on(&self, flank: Flank) -> impl Iterator<Item = &Impact> {
        self.impacts.iter().filter(move |i| i.flank == flank)
    }

    /// Integrator statistics of the run.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Sets the integrator statistics.
    pub(crate) fn set_stats(&mut self, stats: Stats) {
        self.stats = stats;
    }

    /// Sample rate of the grid \[Hz\].
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate
    }

    /// Fraction of the samples with `flank` in contact, from `t_from` on.
    pub fn contact_fraction(&self, flank: Flank, t_from: f64) -> f64 {
        let (mut n, mut hit) = (0usize, 0usize);
        for (t, c) in self.columns.t.iter().zip(&self.columns.contact) {
            if *t >= t_from {
                n += 1;
                hit += usize::from(c.engages(flank));
            }
        }
        if n == 0 { 0.0 } else { hit as f64 / n as f64 }
    }

    /// The samples from index `start` on, as a new response (impacts from that time on).
    /// A `start` at or past the end gives an empty response.
    pub fn tail(&self, start: usize) -> Response {
        let start = start.min(self.len());
        let mut r = Response::with_capacity(self.sample_rate, self.len() - start);
        r.stats = self.stats;
        for i in start..self.len() {
            r.push(&self.sample(i));
        }
        let t0 = self.columns.t.get(start).copied().unwrap_or(f64::INFINITY);
        r.impacts = self.impacts.iter().copied().filter(|i| i.t >= t0).collect();
        r
    }

    /// Writes the response as CSV: [`CSV_HEADER`], then one row per sample, each number in
    /// the shortest form that reads back to the same `f64` (`NaN`, `inf` and `-inf` for
    /// non-finite values). Creates the file's directory if needed.
    ///
    /// # Errors
    /// [`Error::Io`](crate::error::Error::Io) if the file cannot be written.
    #[cfg(feature = "csv")]
    pub fn write_csv(&self, path: impl AsRef<std::path::Path>) -> crate::error::Result<()> {
        write_file(path.as_ref(), |w| self.write_csv_to(w))
    }

    /// Writes the CSV of [`Response::write_csv`] to any writer.
    ///
    /// # Errors
    /// The writer's I/O error.
    #[cfg(feature = "csv")]
    pub fn write_csv_to<W: std::io::Write>(&self, mut writer: W) -> std::io::Result<()> {
        // The rows are formatted into one buffer that is handed to the writer whenever it
        // holds `CHUNK` bytes or more: no allocation per row or field, and no quoting pass
        // (no column name or number needs quotes).
        const CHUNK: usize = 1 << 16;
        let mut buf = Vec::with_capacity(CHUNK + 4096);
        buf.extend_from_slice(CSV_HEADER.as_bytes());
        buf.push(b'\n');
        let mut ryu = ryu::Buffer::new();
        for i in 0..self.len() {
            self.write_csv_row(i, &mut buf, &mut ryu);
            if buf.len() >= CHUNK {
                writer.write_all(&buf)?;
                buf.clear();
            }
        }
        writer.write_all(&buf)?;
        writer.flush()
    }
}

/// Creates `path` (and its directory) and hands a buffered writer of it to `write`; an I/O
/// failure is an [`Error::Io`](crate::error::Error::Io) naming the file.
pub(super) fn write_file(
    path: &std::path::Path,
    write: impl FnOnce(std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> crate::error::Result<()> {
    let io = |source| crate::error::Error::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let file = std::fs::File::create(path).map_err(io)?;
    write(std::io::BufWriter::with_capacity(1 << 16, file)).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header, the column names and the struct agree: a sample whose every field is
    /// distinct comes back from its CSV row in header order.
    #[test]
    fn header_names_and_fields_agree() {
        assert_eq!(CSV_HEADER.split(',').collect::<Vec<_>>(), COLUMN_NAMES);
        assert_eq!(COLUMN_NAMES[0], "t");
        let mut s = Sample::default();
        let mut r = Response::new(1.0);
        r.push(&s);
        s.t = 1.0;
        s.dte = -2.5e-6;
        s.contact = ContactState::Coast;
        s.bearing_force_gear = f64::INFINITY;
        r.push(&s);
        assert_eq!(r.len(), 2);
        assert_eq!(r.dte(), &[0.0, -2.5e-6]);
        assert_eq!(r.sample(1), s);
        #[cfg(feature = "csv")]
        {
            let mut out = Vec::new();
            r.write_csv_to(&mut out).unwrap();
            let text = String::from_utf8(out).unwrap();
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines[0], CSV_HEADER);
            let row: Vec<&str> = lines[2].split(',').collect();
            assert_eq!(row.len(), COLUMN_NAMES.len());
            let at = |name: &str| row[COLUMN_NAMES.iter().position(|n| *n == name).unwrap()];
            assert_eq!(at("t"), "1.0");
            assert_eq!(at("dte"), "-2.5e-6");
            assert_eq!(at("contact"), "-1");
            assert_eq!(at("bearing_force_gear"), "inf");
        }
    }

    #[test]
    fn tail_past_the_end_is_empty() {
        let mut r = Response::new(1.0);
        r.push(&Sample::default());
        assert!(r.tail(5).is_empty());
        assert_eq!(r.tail(0).len(), 1);
    }
}
