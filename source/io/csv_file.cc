#include <perideal/base/input_error.h>
#include <perideal/io/csv_file.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {
    void
    CsvFile::open(const std::string &filename, const std::string &header)
    {
      out.open(filename, std::ios::out | std::ios::trunc);
      if (!out)
        throw std::runtime_error("cannot open '" + filename + "' for writing");
      out << header << '\n' << std::flush;
    }



    void
    CsvFile::write_row(const std::vector<double> &values)
    {
      for (unsigned int i = 0; i < values.size(); ++i)
        {
          if (i > 0)
            out << ',';
          const double v = values[i];
          if (v == std::floor(v) && std::abs(v) < 1e15)
            out << static_cast<long long>(v);
          else
            out << std::setprecision(12) << std::scientific << v
                << std::defaultfloat;
        }
      out << '\n' << std::flush;
    }



    void
    write_file_atomically(const std::string &filename,
                          const std::string &content)
    {
      const std::string tmp = filename + ".tmp";
      {
        std::ofstream out(tmp, std::ios::out | std::ios::trunc);
        if (!out)
          throw std::runtime_error("cannot open '" + tmp + "' for writing");
        out << content;
        if (!out)
          throw std::runtime_error("cannot write '" + tmp + "'");
      }
      if (std::rename(tmp.c_str(), filename.c_str()) != 0)
        throw std::runtime_error("cannot rename '" + tmp + "' to '" + filename +
                                 "'");
    }
  } // namespace IO
} // namespace perideal
