# The plugin SDK: every header a plugin may include (relative to framework/include). A plugin is compiled against
# an include root that holds these alone (<build>/sdk/include, symbolic links), and only these are installed, so a
# plugin that includes anything else fails to build in-tree and out-of-tree alike. Each header here may include only
# headers of this list (checked at build time by the target granum_sdk_closed).
set(GRANUM_SDK_HEADERS
  # the plugin entry point, the parameter schema, errors and the ABI stamp
  granum/plugin.hpp granum/params.hpp granum/settings_schema.hpp granum/diagnostics.hpp granum/abi.hpp
  granum/export.hpp
  granum/config/toml.hpp granum/core/types.hpp granum/core/byte_stream.hpp granum/core/atomic_file.hpp
  # the interfaces a plugin implements and the engine's view of the state
  granum/api/body_template.hpp granum/api/contact_model.hpp granum/api/inserter.hpp granum/api/integrator.hpp
  granum/api/materials.hpp granum/api/motion.hpp granum/api/observer.hpp granum/api/shape_generator.hpp
  granum/api/sim_view.hpp granum/api/state.hpp granum/api/wall.hpp
  # the toolkit for contact laws (the batch loop, SIMD lanes, mixing rules) and integrators (rigid rotation)
  granum/kernels/batched_contact_model.hpp granum/kernels/lanes.hpp granum/kernels/mixing.hpp
  granum/kernels/rigid_rotation.hpp
  # geometry, analysis and output helpers the shipped shapes, walls and observers use
  granum/geometry/mass_properties.hpp granum/geometry/multisphere_axial.hpp granum/geometry/seed_catalogue.hpp
  granum/geometry/shape_template.hpp granum/geometry/size_classes.hpp granum/geometry/stl.hpp
  granum/geometry/triangle_mesh.hpp
  granum/analysis/angle_of_repose.hpp granum/analysis/mass_check.hpp granum/analysis/regime.hpp
  granum/output/svg_picture.hpp granum/output/vtk_writer.hpp
  # data files a plugin reads (body lists, sphere lists)
  granum/io/csv_table.hpp)
