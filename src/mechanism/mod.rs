//! The slider–crank mechanism with a lubricated piston-pin joint (DESIGN.md section 3).
