#ifndef perideal_base_binary_archive_h
#define perideal_base_binary_archive_h

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace perideal
{
  namespace Base
  {
    /** A checkpoint file that is missing, truncated, corrupted or not one
     * of ours. */
    class ArchiveError : public std::runtime_error
    {
    public:
      using std::runtime_error::runtime_error;
    };

    /** Values archived as their bytes: no pointers inside (deal.II's
     * tensors and points qualify though their copy is user-provided). */
    template <typename T>
    struct is_plain
      : std::integral_constant<bool,
                               std::is_standard_layout<T>::value &&
                                 !std::is_pointer<T>::value>
    {};

    /** FNV-1a hash of @p n bytes, continuing from @p hash. */
    std::uint64_t
    fnv1a(const void   *data,
          std::size_t   n,
          std::uint64_t hash = 0xcbf29ce484222325ULL);

    /**
     * One process's binary checkpoint file: raw values in the machine's
     * own layout (a checkpoint resumes on the machine kind that wrote it),
     * each block tagged so that a reader out of step stops at once. The
     * file is written under a temporary name; close() renames it and
     * returns its size and hash for the checkpoint's record.
     */
    class ArchiveWriter
    {
    public:
      explicit ArchiveWriter(const std::string &filename);

      /** Start a block named @p tag (checked by the reader). */
      void
      tag(const std::string &tag);

      template <typename T>
      void
      write(const T &value)
      {
        static_assert(is_plain<T>::value,
                      "only plain values are archived as bytes");
        write_bytes(&value, sizeof(T));
      }

      template <typename T>
      void
      write(const std::vector<T> &values)
      {
        static_assert(is_plain<T>::value,
                      "only plain values are archived as bytes");
        write<std::uint64_t>(values.size());
        write_bytes(values.data(), values.size() * sizeof(T));
      }

      void
      write(const std::string &text);

      void
      write_bytes(const void *data, const std::size_t n);

      /** Flush, rename to the final name; the size and hash of the file. */
      std::pair<std::uint64_t, std::uint64_t>
      close();

    private:
      std::string   filename;
      std::ofstream out;
      std::uint64_t size = 0;
      std::uint64_t hash = 0xcbf29ce484222325ULL;
    };

    /**
     * Reads a file of ArchiveWriter whole, checks its size and hash
     * against those of the record (when given), then hands out the values
     * in the order they were written; every mismatch is an ArchiveError
     * naming the file.
     */
    class ArchiveReader
    {
    public:
      /** @p expected_size and @p expected_hash: 0 to skip the check. */
      ArchiveReader(const std::string  &filename,
                    const std::uint64_t expected_size = 0,
                    const std::uint64_t expected_hash = 0);

      /** Expect the block @p tag next. */
      void
      tag(const std::string &tag);

      template <typename T>
      void
      read(T &value)
      {
        static_assert(is_plain<T>::value,
                      "only plain values are archived as bytes");
        read_bytes(&value, sizeof(T));
      }

      template <typename T>
      T
      get()
      {
        T value;
        read(value);
        return value;
      }

      template <typename T>
      void
      read(std::vector<T> &values)
      {
        static_assert(is_plain<T>::value,
                      "only plain values are archived as bytes");
        const std::uint64_t n = get<std::uint64_t>();
        if (n > (data.size() - position) / std::max<std::size_t>(1, sizeof(T)))
          fail("holds an array longer than the file");
        values.resize(n);
        read_bytes(values.data(), n * sizeof(T));
      }

      void
      read(std::string &text);

      void
      read_bytes(void *target, const std::size_t n);

      /** Whether everything was read. */
      bool
      at_end() const
      {
        return position == data.size();
      }

      const std::string &
      get_filename() const
      {
        return filename;
      }

    private:
      [[noreturn]] void
      fail(const std::string &what) const;

      std::string       filename;
      std::vector<char> data;
      std::size_t       position = 0;
    };
  } // namespace Base
} // namespace perideal

#endif
