pub mod uav_optimum;
