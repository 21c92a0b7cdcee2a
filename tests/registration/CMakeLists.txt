polyskel_add_test(registration
  SOURCES articulated_pose.cpp gaussian_curvature_test.cpp rigid_fit_test.cpp pose_registration_test.cpp
          icp_test.cpp
  DEPS polyskel::registration polyskel::geometry)
