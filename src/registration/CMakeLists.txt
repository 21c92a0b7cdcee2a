polyskel_add_module(registration
  SOURCES gaussian_curvature.cpp rigid_fit.cpp region_of_interest.cpp pose_registration.cpp icp.cpp
          detail/one_ring.cpp detail/kd_tree.cpp
  DEPS polyskel::core polyskel::geometry
  PRIVATE_DEPS TBB::tbb)
