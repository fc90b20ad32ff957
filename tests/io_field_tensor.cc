// A symmetric tensor in the field files. A frame's columns name_xx, name_xy,
// name_xz, name_yy, name_yz, name_zz form one field of six components; the
// HDF5 file holds it as one dataset N x 6 in that order, which the XDMF
// series declares a Tensor6 (XDMF's order: xx, xy, xz, yy, yz, zz), and
// the VTU piece and its .pvtu record hold the six components as scalars
// named as the columns. Every value is distinct (10 i + k at point i,
// component k), so a component in the wrong place or a point shifted
// fails.

#include <perideal/io/field_writer.h>

#include "tests.h"
#include <hdf5.h>

#include <cstring>

using namespace dealii;
using namespace perideal;

namespace
{
  std::string
  read_file(const std::string &filename)
  {
    std::ifstream in(filename, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)),
                       std::istreambuf_iterator<char>());
  }

  /** The appended data block of the VTU array @p name in @p text: the
   * Float32 values after its UInt64 byte count. */
  std::vector<float>
  vtu_array(const std::string &text, const std::string &name)
  {
    const std::size_t at = text.find("Name=\"" + name + "\"");
    if (at == std::string::npos)
      return {};
    const std::size_t o     = text.find("offset=\"", at) + 8;
    const std::size_t start = text.find("<AppendedData encoding=\"raw\">");
    const std::size_t base  = text.find('_', start) + 1;
    const std::size_t where = base + std::stoul(text.substr(o));
    std::uint64_t     bytes;
    std::memcpy(&bytes, text.data() + where, sizeof(bytes));
    std::vector<float> values(bytes / sizeof(float));
    std::memcpy(values.data(), text.data() + where + sizeof(bytes), bytes);
    return values;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  const std::string directory = "field_tensor_output";
  std::filesystem::remove_all(directory);
  std::filesystem::create_directory(directory);

  const unsigned int n = 7;
  auto geometry        = std::make_shared<TimeIntegration::FieldGeometry>();
  for (unsigned int i = 0; i < n; ++i)
    geometry->points.emplace_back(i, 0., 0.);
  TimeIntegration::FieldFrame frame;
  frame.geometry = geometry;
  std::vector<std::string> names;
  for (const char *suffix : TimeIntegration::tensor_suffixes)
    names.push_back(std::string("stress") + suffix);
  names.push_back("von_mises");
  frame.set_columns(names, n);
  frame.fill_rows([](const std::size_t i, double *row) {
    for (unsigned int k = 0; k < 7; ++k)
      row[k] = 10. * i + k;
  });
  perideal_tests::check(frame.arrays.size() == 2 &&
                          frame.arrays[0].name == "stress" &&
                          frame.arrays[0].n_components == 6 &&
                          frame.arrays[1].n_components == 1,
                        "six tensor columns make one field");
  bool at_ok = true;
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int k = 0; k < 7; ++k)
      at_ok = at_ok && frame.at(i, k) == float(10. * i + k);
  perideal_tests::check(at_ok, "each column reads back at its point");

  {
    IO::FieldWriter writer(directory, "pd_fields", true, true, MPI_COMM_WORLD);
    writer.write(frame, 0.);
  }

  // HDF5: one dataset N x 6, row i = (10 i, 10 i + 1, ..., 10 i + 5).
  const hid_t        h5  = H5Fopen((directory + "/pd_fields-00000.h5").c_str(),
                           H5F_ACC_RDONLY,
                           H5P_DEFAULT);
  const hid_t        set = H5Dopen2(h5, "stress", H5P_DEFAULT);
  const hid_t        space   = H5Dget_space(set);
  hsize_t            dims[2] = {0, 0};
  const int          rank    = H5Sget_simple_extent_dims(space, dims, nullptr);
  std::vector<float> stored(n * 6);
  H5Dread(set, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, stored.data());
  H5Sclose(space);
  H5Dclose(set);
  const bool separate = H5Lexists(h5, "stress_xx", H5P_DEFAULT) > 0;
  H5Fclose(h5);
  bool h5_ok = rank == 2 && dims[0] == n && dims[1] == 6 && !separate;
  for (unsigned int i = 0; h5_ok && i < n; ++i)
    for (unsigned int k = 0; k < 6; ++k)
      h5_ok = h5_ok && stored[6 * i + k] == float(10. * i + k);
  perideal_tests::check(h5_ok, "HDF5: one dataset N x 6, xx xy xz yy yz zz");
  const std::string xdmf = read_file(directory + "/pd_fields.xdmf");
  perideal_tests::check(
    xdmf.find("<Attribute Name=\"stress\" AttributeType=\"Tensor6\"") !=
        std::string::npos &&
      xdmf.find("Dimensions=\"7 6\"") != std::string::npos,
    "XDMF: a Tensor6 attribute of N x 6");

  // VTU: six scalars named as the columns, with their values.
  const std::string piece  = read_file(directory + "/pd_fields-00000.0000.vtu");
  const std::string record = read_file(directory + "/pd_fields-00000.pvtu");
  bool              vtu_ok = true;
  for (unsigned int k = 0; k < 6; ++k)
    {
      const std::vector<float> v = vtu_array(piece, names[k]);
      vtu_ok                     = vtu_ok && v.size() == n &&
               record.find("Name=\"" + names[k] + "\"/>") != std::string::npos;
      for (unsigned int i = 0; vtu_ok && i < n; ++i)
        vtu_ok = v[i] == float(10. * i + k);
    }
  vtu_ok = vtu_ok && piece.find("Name=\"stress\"") == std::string::npos;
  perideal_tests::check(vtu_ok, "VTU: the six components as named scalars");
}
