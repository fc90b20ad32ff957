#include <perideal/base/input_error.h>
#include <perideal/base/system_error.h>
#include <perideal/io/csv_file.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {

    void
    CsvFile::open(const std::string  &filename,
                  const std::string  &header,
                  const std::uint64_t continue_at)
    {
      this->filename = filename;
      if (continue_at > 0)
        {
          // A restart: the rows up to the checkpoint stay, later ones
          // (written after it by the interrupted run) go.
          std::error_code     error;
          const std::uint64_t size =
            std::filesystem::file_size(filename, error);
          if (error || size < continue_at)
            throw std::runtime_error(
              "cannot continue '" + filename + "': it " +
              (error ?
                 std::string("is missing") :
                 "is shorter than at the checkpoint (" + std::to_string(size) +
                   " of " + std::to_string(continue_at) + " bytes)") +
              "; restart in the output directory of the interrupted run");
          std::filesystem::resize_file(filename, continue_at);
          out.open(filename, std::ios::out | std::ios::app);
          if (!out)
            throw std::runtime_error("cannot open '" + filename +
                                     "' for writing");
          written = continue_at;
          return;
        }
      out.open(filename, std::ios::out | std::ios::trunc);
      if (!out)
        throw std::runtime_error("cannot open '" + filename + "' for writing");
      out << header << '\n' << std::flush;
      written = header.size() + 1;
    }



    void
    CsvFile::write_row(const std::vector<double> &values)
    {
      // std::to_chars writes what the stream did with std::scientific and
      // precision 12 (and nan, inf like printf), several times faster.
      char buffer[32];
      for (unsigned int i = 0; i < values.size(); ++i)
        {
          if (i > 0)
            pending += ',';
          const double         v = values[i];
          std::to_chars_result r;
          if (v == std::floor(v) && std::abs(v) < 1e15)
            r = std::to_chars(buffer,
                              buffer + sizeof(buffer),
                              static_cast<long long>(v));
          else
            r = std::to_chars(buffer,
                              buffer + sizeof(buffer),
                              v,
                              std::chars_format::scientific,
                              12);
          pending.append(buffer, r.ptr);
        }
      pending += '\n';
    }



    void
    CsvFile::flush()
    {
      if (pending.empty() || !out.is_open())
        return;
      // Writes into a file that was deleted succeed and are lost: a run
      // whose output directory was removed stops instead of ending well.
      std::error_code error;
      if (!std::filesystem::exists(filename, error) && !error)
        throw std::runtime_error("the table '" + filename +
                                 "' was removed during the run (with the "
                                 "output directory?): its rows would be lost");
      out.write(pending.data(), pending.size());
      out.flush();
      if (!out)
        {
          // Cut what got out of the rows: the table ends with whole rows.
          const int       error = errno;
          std::error_code ignored;
          std::filesystem::resize_file(filename, written, ignored);
          throw std::runtime_error("cannot write the table '" + filename + "'" +
                                   Base::system_reason(error));
        }
      written += pending.size();
      pending.clear();
    }



    CsvFile::~CsvFile()
    {
      if (!pending.empty() && out.is_open() && out)
        {
          out.write(pending.data(), pending.size());
          out.flush();
        }
    }



    void
    put_in_place(const std::string &complete,
                 const std::string &filename,
                 const Replace      how)
    {
#ifdef RENAME_EXCHANGE
      if (how == Replace::swap && ::renameat2(AT_FDCWD,
                                              complete.c_str(),
                                              AT_FDCWD,
                                              filename.c_str(),
                                              RENAME_EXCHANGE) == 0)
        {
          // The old content, now under the temporary name; if it stays
          // (the process killed here), the next write replaces it.
          ::unlink(complete.c_str());
          return;
        }
#else
      (void)how;
#endif
      if (std::rename(complete.c_str(), filename.c_str()) != 0)
        throw std::runtime_error("cannot rename '" + complete + "' to '" +
                                 filename + "'" + Base::system_reason(errno));
    }



    void
    write_file_atomically(const std::string &filename,
                          const std::string &content,
                          const Replace      how)
    {
      const std::string tmp = filename + ".tmp";
      std::ofstream     out(tmp, std::ios::out | std::ios::trunc);
      if (!out)
        throw std::runtime_error("cannot open '" + tmp + "' for writing" +
                                 Base::system_reason(errno));
      out << content;
      // A full disk may show only when the buffer goes out at the close.
      out.close();
      if (!out)
        {
          const int error = errno;
          std::remove(tmp.c_str());
          throw std::runtime_error("cannot write '" + filename + "'" +
                                   Base::system_reason(error));
        }
      put_in_place(tmp, filename, how);
    }
  } // namespace IO
} // namespace perideal
