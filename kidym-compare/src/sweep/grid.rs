//! The grid of base placements: `x=A:B:N,y=…,z=…,yaw=…`.

use super::Placement;
use core::fmt;

/// One axis of the grid: `count` values from `from` to `to`, ends included (one value,
/// `from`, when `count` is 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// The first value.
    pub from: f64,
    /// The last value.
    pub to: f64,
    /// How many values.
    pub count: usize,
}

impl Axis {
    /// The single value `v`.
    pub fn fixed(v: f64) -> Self {
        Axis {
            from: v,
            to: v,
            count: 1,
        }
    }

    /// Value `k` (`k < count`): `from + k (to − from) / (count − 1)`, exactly `to` at the
    /// last; always finite (where `to − from` overflows, as for `-1e308:1e308`, the
    /// weighted mean `from (1 − s) + to s` instead).
    pub fn value(&self, k: usize) -> f64 {
        if self.count <= 1 || k == 0 {
            self.from
        } else if k + 1 == self.count {
            self.to
        } else {
            let s = k as f64 / (self.count - 1) as f64;
            let span = self.to - self.from;
            if span.is_finite() {
                self.from + span * s
            } else {
                self.from * (1.0 - s) + self.to * s
            }
        }
    }
}

/// The placements swept: every combination of the axes' values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Base x, m.
    pub x: Axis,
    /// Base y, m.
    pub y: Axis,
    /// Base z, m.
    pub z: Axis,
    /// Base turn about z, rad.
    pub yaw: Axis,
}

/// The most cells a sweep takes (each is a whole comparison).
pub const MAX_CELLS: usize = 1_000_000;

impl Grid {
    /// The number of placements.
    pub fn len(&self) -> usize {
        self.x.count * self.y.count * self.z.count * self.yaw.count
    }

    /// Whether the grid is empty (never, for a parsed one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Placement number `i` (`i < len`): yaw varies fastest, then z, y, x.
    pub fn placement(&self, i: usize) -> Placement {
        let iw = i % self.yaw.count;
        let r = i / self.yaw.count;
        let iz = r % self.z.count;
        let r = r / self.z.count;
        let iy = r % self.y.count;
        let ix = r / self.y.count;
        Placement {
            x: self.x.value(ix),
            y: self.y.value(iy),
            z: self.z.value(iz),
            yaw: self.yaw.value(iw),
        }
    }

    /// Parses `x=A:B:N,y=A:B:N,z=…,yaw=…`: each axis `name=A:B:N` (N values from A to B)
    /// or `name=V` (fixed); an axis left out stays at 0. Lengths in m, yaw in rad.
    ///
    /// ```
    /// let g = kidym_compare::sweep::Grid::parse("x=0:1:3,yaw=0.5").unwrap();
    /// assert_eq!(g.len(), 3);
    /// assert_eq!(g.placement(2).x, 1.0);
    /// assert_eq!(g.placement(2).yaw, 0.5);
    /// assert!(kidym_compare::sweep::Grid::parse("x=0:1").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Grid, GridError> {
        let mut axes: [Option<Axis>; 4] = [None; 4];
        const NAMES: [&str; 4] = ["x", "y", "z", "yaw"];
        for part in text.split(',').map(str::trim) {
            let err = |why: String| GridError {
                part: part.to_string(),
                why,
            };
            if part.is_empty() {
                return Err(err(
                    "an empty axis (a comma too many?): expected `name=A:B:N` or `name=V`".into(),
                ));
            }
            let (name, value) = part
                .split_once('=')
                .ok_or_else(|| err("expected `name=A:B:N` or `name=V`".into()))?;
            let k = NAMES
                .iter()
                .position(|n| *n == name.trim())
                .ok_or_else(|| {
                    let case = NAMES
                        .iter()
                        .find(|n| n.eq_ignore_ascii_case(name.trim()))
                        .map(|n| format!(" (did you mean `{n}`? the names are lower case)"))
                        .unwrap_or_default();
                    err(format!(
                        "unknown axis `{}`; the axes are x, y, z, yaw{case}",
                        name.trim()
                    ))
                })?;
            if axes[k].is_some() {
                return Err(err(format!("axis `{}` is given twice", NAMES[k])));
            }
            let number = |s: &str| -> Result<f64, GridError> {
                s.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| err(format!("`{}` is not a finite number", s.trim())))
            };
            let fields: Vec<&str> = value.split(':').collect();
            let axis = match fields[..] {
                [v] => Axis::fixed(number(v)?),
                [a, b, n] => {
                    let n = n.trim();
                    let whole = !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit());
                    let count = match n.parse::<usize>() {
                        Ok(c) if c >= 1 => c,
                        // all digits but beyond usize: too many, not "not a whole number"
                        Err(_) if whole => {
                            return Err(err(format!(
                                "the count `{n}` is too large: a sweep takes at most {MAX_CELLS} placements"
                            )));
                        }
                        _ => {
                            return Err(err(format!(
                                "the count `{n}` must be a whole number, at least 1"
                            )));
                        }
                    };
                    let (from, to) = (number(a)?, number(b)?);
                    if count == 1 && from != to {
                        return Err(err("one value from A to B: give A = B, or `name=V`".into()));
                    }
                    Axis { from, to, count }
                }
                _ => {
                    return Err(err(
                        "expected `name=A:B:N` (N values from A to B) or `name=V`".into(),
                    ));
                }
            };
            axes[k] = Some(axis);
        }
        let [x, y, z, yaw] = axes.map(|a| a.unwrap_or(Axis::fixed(0.0)));
        let grid = Grid { x, y, z, yaw };
        let cells = [x, y, z, yaw]
            .iter()
            .try_fold(1_usize, |a, ax| a.checked_mul(ax.count))
            .unwrap_or(usize::MAX);
        if cells > MAX_CELLS {
            return Err(GridError {
                part: text.to_string(),
                why: format!("{cells} placements; a sweep takes at most {MAX_CELLS}"),
            });
        }
        Ok(grid)
    }
}

/// A grid that does not parse: the part at fault and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GridError {
    /// The part of the text at fault.
    pub part: String,
    /// What is wrong and what would be right.
    pub why: String,
}

impl fmt::Display for GridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`: {}", self.part, self.why)
    }
}

impl std::error::Error for GridError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_axes_and_orders_cells() {
        let g = Grid::parse("x=-1:1:3, y=0:0.5:2,z=0.25,yaw=0:3:4").unwrap();
        assert_eq!(g.len(), 24);
        assert_eq!(
            g.placement(0),
            Placement {
                x: -1.0,
                y: 0.0,
                z: 0.25,
                yaw: 0.0
            }
        );
        assert_eq!(
            g.placement(23),
            Placement {
                x: 1.0,
                y: 0.5,
                z: 0.25,
                yaw: 3.0
            }
        );
        assert_eq!(g.placement(1).yaw, 1.0);
        assert_eq!(g.placement(4).y, 0.5);
        assert_eq!(g.placement(8).x, 0.0);
    }

    #[test]
    fn values_stay_finite_where_the_span_overflows() {
        // `to - from` is infinite here: the middle values were `inf` in the sweep's CSV
        let a = Grid::parse("x=-1.7e308:1.7e308:5").unwrap().x;
        let v: Vec<f64> = (0..5).map(|k| a.value(k)).collect();
        for (got, want) in v.iter().zip([-1.7e308, -8.5e307, 0.0, 8.5e307, 1.7e308]) {
            assert!(
                got.is_finite() && (got - want).abs() <= 1e-15 * want.abs(),
                "{v:?}"
            );
        }
        // an ordinary span keeps its values
        let b = Grid::parse("x=-1:1:3").unwrap().x;
        assert_eq!([b.value(0), b.value(1), b.value(2)], [-1.0, 0.0, 1.0]);
    }

    #[test]
    fn says_what_is_wrong() {
        for (text, says) in [
            ("x=0:1", "expected `name=A:B:N`"),
            ("w=1", "unknown axis `w`"),
            ("x=1,x=2", "given twice"),
            ("x=0:1:0", "at least 1"),
            ("x=a:1:2", "`a` is not a finite number"),
            ("x=0:1:1", "give A = B"),
            ("x", "expected"),
            ("x=0:1:1000,y=0:1:1000,z=0:1:2", "at most"),
            ("x=0:1:18446744073709551616", "is too large"),
            ("x=0:1:2,", "an empty axis"),
            ("X=0", "did you mean `x`?"),
        ] {
            let e = Grid::parse(text).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
