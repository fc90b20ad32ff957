#include <perideal/time_integration/field_frame.h>

namespace perideal
{
  namespace TimeIntegration
  {
    void
    FieldFrame::set_columns(const std::vector<std::string> &column_names,
                            const std::size_t               n_points)
    {
      AssertThrow(column_names.size() <= max_columns,
                  dealii::ExcMessage("a field frame has at most " +
                                     std::to_string(max_columns) + " columns"));
      if (column_names != names)
        {
          names = column_names;
          arrays.clear();
          for (unsigned int c = 0; c < names.size(); ++c)
            {
              const std::string &name = names[c];
              const std::string  base =
                name.size() > 2 ? name.substr(0, name.size() - 2) : "";
              const std::string tensor_base =
                name.size() > 3 ? name.substr(0, name.size() - 3) : "";
              bool tensor = c + 5 < names.size() && !tensor_base.empty();
              for (unsigned int k = 0; tensor && k < 6; ++k)
                tensor = names[c + k] == tensor_base + tensor_suffixes[k];
              if (tensor)
                {
                  arrays.push_back({tensor_base, c, 6});
                  c += 5;
                }
              else if (c + 2 < names.size() && name.size() > 2 &&
                       name.substr(name.size() - 2) == "_x" &&
                       names[c + 1] == base + "_y" &&
                       names[c + 2] == base + "_z")
                {
                  arrays.push_back({base, c, 3});
                  c += 2;
                }
              else
                arrays.push_back({name, c, 1});
            }
        }
      n = n_points;
      column_start.resize(names.size());
      column_stride.resize(names.size());
      for (const FieldArray &a : arrays)
        for (unsigned int k = 0; k < a.n_components; ++k)
          {
            column_start[a.first_column + k]  = n * a.first_column + k;
            column_stride[a.first_column + k] = a.n_components;
          }
      values.resize(n * names.size());
    }
  } // namespace TimeIntegration
} // namespace perideal
