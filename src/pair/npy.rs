//! A response as a NumPy `.npy` file: one structured array, a record per sample, a named
//! field per column (`<f8`, the contact code `|i1`), so that `numpy.load` returns the
//! columns by name (`a["dte"]`) and `pandas.DataFrame(a)` or `polars.from_numpy(a)` a
//! table, with no parser. The format (version 1.0) is a magic string, a header that is a
//! Python dict literal padded to a multiple of 64 bytes, and the raw little-endian records.

use super::response::{COLUMN_NAMES, ContactState, Response};

/// A value of one output column as a field of a NumPy record.
pub(crate) trait NpyField: Copy {
    /// The field's NumPy type string.
    const DESCR: &'static str;
    /// Appends the value's little-endian bytes.
    fn write_le(self, out: &mut Vec<u8>);
}

impl NpyField for f64 {
    const DESCR: &'static str = "<f8";
    #[inline]
    fn write_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl NpyField for ContactState {
    const DESCR: &'static str = "|i1";
    #[inline]
    fn write_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.code().to_le_bytes());
    }
}

/// The `.npy` header for `len` records with the given field type strings.
pub(crate) fn header(len: usize, descrs: &[&str]) -> Vec<u8> {
    let fields: Vec<String> = COLUMN_NAMES
        .iter()
        .zip(descrs)
        .map(|(name, d)| format!("('{name}', '{d}')"))
        .collect();
    let dict = format!(
        "{{'descr': [{}], 'fortran_order': False, 'shape': ({len},), }}",
        fields.join(", ")
    );
    // Magic (6) + version (2) + length (2) + dict + padding + '\n', a multiple of 64.
    let unpadded = 10 + dict.len() + 1;
    let pad = unpadded.next_multiple_of(64) - unpadded;
    let mut out = Vec::with_capacity(unpadded + pad);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    let header_len = u16::try_from(dict.len() + pad + 1).expect("a header below 64 KiB");
    out.extend_from_slice(&header_len.to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.extend(std::iter::repeat_n(b' ', pad));
    out.push(b'\n');
    out
}

impl Response {
    /// Writes the response as a NumPy `.npy` file: a structured array of
    /// [`len`](Response::len) records whose fields are the columns of
    /// [`COLUMN_NAMES`], in that order, `<f8` each but `contact`
    /// (`|i1`, the code of [`ContactState::code`]). Creates the file's directory if needed.
    ///
    /// ```python
    /// a = numpy.load("paper.npy"); a["dte"]; pandas.DataFrame(a)
    /// ```
    ///
    /// # Errors
    /// [`Error::Io`](crate::error::Error::Io) if the file cannot be written.
    pub fn write_npy(&self, path: impl AsRef<std::path::Path>) -> crate::error::Result<()> {
        super::response::write_file(path.as_ref(), |w| self.write_npy_to(w))
    }

    /// Writes the `.npy` of [`Response::write_npy`] to any writer.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write_npy_to<W: std::io::Write>(&self, mut writer: W) -> std::io::Result<()> {
        writer.write_all(&header(self.len(), &Self::npy_descrs()))?;
        let mut buf = Vec::with_capacity(1 << 16);
        for i in 0..self.len() {
            self.write_npy_record(i, &mut buf);
            if buf.len() >= (1 << 16) - 256 {
                writer.write_all(&buf)?;
                buf.clear();
            }
        }
        writer.write_all(&buf)?;
        writer.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::super::response::Sample;
    use super::*;

    #[test]
    fn the_header_is_aligned_and_describes_every_column() {
        let h = header(7, &Response::npy_descrs());
        assert_eq!(&h[..8], b"\x93NUMPY\x01\x00");
        assert_eq!(h.len() % 64, 0);
        let len = u16::from_le_bytes([h[8], h[9]]) as usize;
        assert_eq!(10 + len, h.len());
        assert_eq!(*h.last().unwrap(), b'\n');
        let dict = std::str::from_utf8(&h[10..]).unwrap();
        assert!(dict.starts_with("{'descr': [('t', '<f8'), ('dte', '<f8'), "));
        assert!(dict.contains("('contact', '|i1')"));
        assert!(dict.contains("'fortran_order': False, 'shape': (7,), }"));
        assert_eq!(dict.matches("('").count(), COLUMN_NAMES.len());
    }

    #[test]
    fn records_round_trip() {
        let mut r = Response::new(1.0);
        let mut s = Sample::default();
        for i in 0..3 {
            s.t = i as f64;
            s.dte = -1e-6 * i as f64;
            s.contact = ContactState::Coast;
            s.bearing_force_gear = f64::NAN;
            r.push(&s);
        }
        let mut out = Vec::new();
        r.write_npy_to(&mut out).unwrap();
        let h = header(3, &Response::npy_descrs()).len();
        let record = 8 * (COLUMN_NAMES.len() - 1) + 1;
        assert_eq!(out.len(), h + 3 * record);
        let contact = COLUMN_NAMES.iter().position(|n| *n == "contact").unwrap();
        let f64_at = |row: usize, col: usize| {
            let at = h + row * record + 8 * col - if col > contact { 7 } else { 0 };
            f64::from_le_bytes(out[at..at + 8].try_into().unwrap())
        };
        assert_eq!(f64_at(2, 0), 2.0);
        assert_eq!(f64_at(2, 1), -2e-6);
        assert_eq!(out[h + record + 8 * contact] as i8, -1);
        assert!(f64_at(1, COLUMN_NAMES.len() - 1).is_nan());
    }
}
