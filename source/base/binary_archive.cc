#include <perideal/base/binary_archive.h>
#include <perideal/base/system_error.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace perideal
{
  namespace Base
  {
    namespace
    {
      /** First bytes of every archive: ours, and of this layout (2: the
       * PD nodes hold H = F - I instead of F). */
      const char magic[] = "PeriDeal checkpoint 2\n";
    } // namespace



    std::uint64_t
    fnv1a(const void *data, std::size_t n, std::uint64_t hash)
    {
      const unsigned char *p = static_cast<const unsigned char *>(data);
      for (std::size_t i = 0; i < n; ++i)
        {
          hash ^= p[i];
          hash *= 0x100000001b3ULL;
        }
      return hash;
    }



    ArchiveWriter::ArchiveWriter(const std::string &filename)
      : filename(filename)
      , out(filename + ".tmp", std::ios::binary | std::ios::trunc)
    {
      if (!out)
        throw ArchiveError("cannot create the checkpoint file '" + filename +
                           ".tmp'");
      write_bytes(magic, sizeof(magic) - 1);
    }



    void
    ArchiveWriter::tag(const std::string &tag)
    {
      write(tag);
    }



    void
    ArchiveWriter::write(const std::string &text)
    {
      write<std::uint64_t>(text.size());
      write_bytes(text.data(), text.size());
    }



    void
    ArchiveWriter::write_bytes(const void *data, const std::size_t n)
    {
      out.write(static_cast<const char *>(data),
                static_cast<std::streamsize>(n));
      size += n;
      hash = fnv1a(data, n, hash);
    }



    std::pair<std::uint64_t, std::uint64_t>
    ArchiveWriter::close()
    {
      out.flush();
      bool good  = static_cast<bool>(out);
      int  error = good ? 0 : errno;
      out.close();
      if (good && !out)
        {
          good  = false;
          error = errno;
        }
      if (!good)
        {
          // Not left behind: on a full disk it holds space the rest needs.
          std::remove((filename + ".tmp").c_str());
          throw ArchiveError("cannot write the checkpoint file '" + filename +
                             "'" + system_reason(error));
        }
      std::filesystem::rename(filename + ".tmp", filename);
      return {size, hash};
    }



    ArchiveReader::ArchiveReader(const std::string  &filename,
                                 const std::uint64_t expected_size,
                                 const std::uint64_t expected_hash)
      : filename(filename)
    {
      std::ifstream in(filename, std::ios::binary | std::ios::ate);
      if (!in)
        fail("is missing");
      const std::streamoff n = in.tellg();
      if (expected_size != 0 && static_cast<std::uint64_t>(n) != expected_size)
        fail("is truncated or altered: " + std::to_string(n) +
             " bytes instead of " + std::to_string(expected_size));
      data.resize(static_cast<std::size_t>(n));
      in.seekg(0);
      in.read(data.data(), n);
      if (!in)
        fail("is unreadable");
      if (expected_hash != 0 &&
          fnv1a(data.data(), data.size()) != expected_hash)
        fail("is corrupted (its hash differs from the record's)");
      if (data.size() < sizeof(magic) - 1 ||
          std::memcmp(data.data(), magic, sizeof(magic) - 1) != 0)
        fail("is not a PeriDeal checkpoint of this version");
      position = sizeof(magic) - 1;
    }



    void
    ArchiveReader::tag(const std::string &tag)
    {
      std::string found;
      read(found);
      if (found != tag)
        fail("holds '" + found + "' where '" + tag +
             "' was expected (written by another version?)");
    }



    void
    ArchiveReader::read(std::string &text)
    {
      const std::uint64_t n = get<std::uint64_t>();
      if (n > data.size() - position)
        fail("holds a text longer than the file");
      text.assign(data.data() + position, n);
      position += n;
    }



    void
    ArchiveReader::read_bytes(void *target, const std::size_t n)
    {
      if (n > data.size() - position)
        fail("ends early");
      std::memcpy(target, data.data() + position, n);
      position += n;
    }



    void
    ArchiveReader::fail(const std::string &what) const
    {
      throw ArchiveError("checkpoint file '" + filename + "' " + what);
    }
  } // namespace Base
} // namespace perideal
