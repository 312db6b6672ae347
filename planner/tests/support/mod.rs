pub mod continuous;
pub mod uav_optimum;
