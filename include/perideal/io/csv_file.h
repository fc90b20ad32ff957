#ifndef perideal_io_csv_file_h
#define perideal_io_csv_file_h

#include <fstream>
#include <string>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /**
     * A comma-separated table that grows by rows. Every row is flushed when
     * written, so a run that stops early keeps everything up to its last
     * output step.
     */
    class CsvFile
    {
    public:
      /** Create @p filename (replacing an old one) and write @p header. */
      void
      open(const std::string &filename, const std::string &header);

      bool
      is_open() const
      {
        return out.is_open();
      }

      /** Write one row; integers are printed without exponent. */
      void
      write_row(const std::vector<double> &values);

    private:
      std::ofstream out;
    };

    /** Write @p content to @p filename through a temporary file and a rename.
     */
    void
    write_file_atomically(const std::string &filename,
                          const std::string &content);
  } // namespace IO
} // namespace perideal

#endif
