//! Loading domain, problem and plan files into a SourceMap and ASTs (being written).
