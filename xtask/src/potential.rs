//! `cargo xtask potential`: a map's harmonic field as CSV.

use std::io::{BufWriter, Write};

use sculpt_grid::Cell;
use sculpt_harmonic::DirectSolver;

use crate::{Failure, flags, load_grid, parse_cell};

impl flags::Potential {
    pub(crate) fn run(self) -> Result<(), Failure> {
        let use_phi = match self.field.as_deref() {
            None | Some("psi") => false,
            Some("phi") => true,
            Some(other) => {
                return Err(Failure::input(anyhow::anyhow!(
                    "--field {other:?}: expected `psi` or `phi`"
                )));
            }
        };
        let grid = load_grid(&self.map)?;
        let goal = parse_cell("goal", &self.goal)?;
        let solver = DirectSolver::new(&grid).map_err(Failure::input)?;
        let field = solver.field(&[goal]).map_err(|e| {
            Failure::input(anyhow::Error::new(e).context(format!("map {}", self.map.display())))
        })?;
        let stdout = std::io::stdout();
        let mut out = BufWriter::new(stdout.lock());
        let mut line = String::new();
        for r in 0..grid.rows() {
            line.clear();
            for c in 0..grid.cols() {
                if c > 0 {
                    line.push(',');
                }
                let cell = Cell::new(r, c);
                let v = if use_phi {
                    field.phi(cell)
                } else {
                    field.psi(cell)
                };
                line.push_str(&format!("{v:e}"));
            }
            line.push('\n');
            if out.write_all(line.as_bytes()).is_err() {
                return Ok(()); // closed pipe: stop quietly
            }
        }
        let _ = out.flush();
        Ok(())
    }
}
