#ifndef perideal_io_csv_file_h
#define perideal_io_csv_file_h

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /**
     * A comma-separated table that grows by rows. Rows are collected in
     * memory and written to the file by flush(), which the writer calls
     * at the end of every output step, so a run that stops early keeps
     * everything up to its last output step. The destructor flushes too.
     */
    class CsvFile
    {
    public:
      /** Create @p filename (replacing an old one) and write @p header;
       * or, with @p continue_at > 0 (a restart), keep the file's first
       * @p continue_at bytes and append after them. */
      void
      open(const std::string  &filename,
           const std::string  &header,
           const std::uint64_t continue_at = 0);
      /** Bytes in the file after the latest flush(). */
      std::uint64_t
      size() const
      {
        return written;
      }

      bool
      is_open() const
      {
        return out.is_open();
      }

      /** Add one row; integers are printed without exponent, other values
       * with 12 digits after the point in scientific notation. */
      void
      write_row(const std::vector<double> &values);

      /** Write the rows added since the last flush to the file. */
      void
      flush();

      ~CsvFile();

    private:
      std::string   filename;
      std::ofstream out;
      std::string   pending;
      std::uint64_t written = 0;
    };

    /** How write_file_atomically() puts the new file in place. */
    enum class Replace
    {
      /** std::rename: ext4 flushes a file renamed over an existing one,
       * so after a power loss it holds the old or the new content. */
      rename,
      /** Exchange the two names (Linux renameat2) and remove the old
       * content: as atomic for a reader or a killed process, not flushed,
       * and 0.1-1 ms cheaper per call on ext4 here, 1-2 ms for a frame's
       * megabytes. For the series files that every field frame rewrites,
       * and for the frames of a run into a directory that holds an
       * earlier run's; a rename where the exchange is not available
       * (first write, other file systems). */
      swap
    };

    /** Put the complete file @p complete in place as @p filename, as
     * @p how says; throws if that fails. */
    void
    put_in_place(const std::string &complete,
                 const std::string &filename,
                 const Replace      how);

    /** Write @p content to @p filename through a temporary file, put in
     * place as @p how says. */
    void
    write_file_atomically(const std::string &filename,
                          const std::string &content,
                          const Replace      how = Replace::rename);
  } // namespace IO
} // namespace perideal

#endif
