//! Gzip decompression on a thread of its own, so that inflating and parsing overlap.
//!
//! Reading a `.gz` mesh is two sequential passes over the data on one core: inflating (about
//! 240 MB/s here, 45 ms for the 11 MB of the Igea OFF) and parsing the text. A reader thread
//! inflates into chunks handed over through a bounded channel while the caller parses the
//! previous ones; the parser sees the same bytes in the same order, so results and errors
//! are unchanged.

use std::io::{self, BufRead, Read};
use std::sync::mpsc::{Receiver, sync_channel};
use std::thread::JoinHandle;

/// Bytes per chunk handed from the inflating thread to the parser.
const CHUNK: usize = 1 << 20;

/// Chunks in flight: enough to keep both sides busy, few enough to bound the memory.
const IN_FLIGHT: usize = 4;

/// A [`BufRead`] over the output of a decoder running on its own thread.
pub(crate) struct ThreadedReader {
    chunks: Option<Receiver<io::Result<Vec<u8>>>>,
    current: Vec<u8>,
    pos: usize,
    worker: Option<JoinHandle<()>>,
}

impl ThreadedReader {
    /// Starts reading `decoder` on a new thread.
    pub(crate) fn new<R: Read + Send + 'static>(mut decoder: R) -> io::Result<ThreadedReader> {
        let (tx, rx) = sync_channel(IN_FLIGHT);
        let worker = std::thread::Builder::new()
            .name("imseg-inflate".into())
            .spawn(move || {
                loop {
                    let mut chunk = vec![0u8; CHUNK];
                    let mut filled = 0;
                    let result = loop {
                        match decoder.read(&mut chunk[filled..]) {
                            Ok(0) => break Ok(()),
                            Ok(k) => {
                                filled += k;
                                if filled == CHUNK {
                                    break Ok(());
                                }
                            }
                            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                            Err(e) => break Err(e),
                        }
                    };
                    chunk.truncate(filled);
                    let last = filled < CHUNK;
                    let message = match result {
                        Ok(()) => Ok(chunk),
                        Err(e) => {
                            // Hand over what was inflated before the error, then the error.
                            if !chunk.is_empty() && tx.send(Ok(chunk)).is_err() {
                                return;
                            }
                            Err(e)
                        }
                    };
                    let failed = message.is_err();
                    // A closed channel means the parser stopped early: nothing more to do.
                    if tx.send(message).is_err() || last || failed {
                        return;
                    }
                }
            })?;
        Ok(ThreadedReader {
            chunks: Some(rx),
            current: Vec::new(),
            pos: 0,
            worker: Some(worker),
        })
    }
}

impl Read for ThreadedReader {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let available = self.fill_buf()?;
        let k = available.len().min(buf.len());
        buf[..k].copy_from_slice(&available[..k]);
        self.consume(k);
        Ok(k)
    }
}

impl BufRead for ThreadedReader {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        while self.pos == self.current.len() {
            let Some(rx) = &self.chunks else {
                return Ok(&[]);
            };
            match rx.recv() {
                Ok(Ok(chunk)) => {
                    self.current = chunk;
                    self.pos = 0;
                }
                Ok(Err(e)) => {
                    self.chunks = None;
                    return Err(e);
                }
                // The worker finished (after its last chunk) or died.
                Err(_) => {
                    self.chunks = None;
                    if let Some(w) = self.worker.take() {
                        if w.join().is_err() {
                            return Err(io::Error::other("the decompression thread panicked"));
                        }
                    }
                    return Ok(&[]);
                }
            }
        }
        Ok(&self.current[self.pos..])
    }

    fn consume(&mut self, amount: usize) {
        self.pos = (self.pos + amount).min(self.current.len());
    }
}

impl Drop for ThreadedReader {
    fn drop(&mut self) {
        // Closing the channel first lets a worker blocked on a full channel exit.
        self.chunks = None;
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader that yields `data` in pieces of `step` bytes and then, optionally, an error.
    struct Pieces {
        data: Vec<u8>,
        at: usize,
        step: usize,
        fail: bool,
    }

    impl Read for Pieces {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            if self.at == self.data.len() {
                return if self.fail {
                    Err(io::Error::new(
                        io::ErrorKind::InvalidData,
                        "corrupt deflate stream",
                    ))
                } else {
                    Ok(0)
                };
            }
            let k = self.step.min(buf.len()).min(self.data.len() - self.at);
            buf[..k].copy_from_slice(&self.data[self.at..self.at + k]);
            self.at += k;
            Ok(k)
        }
    }

    fn data(n: usize) -> Vec<u8> {
        (0..n).map(|i| (i * 31 % 251) as u8).collect()
    }

    #[test]
    fn delivers_every_byte_in_order() {
        for n in [0, 1, CHUNK - 1, CHUNK, CHUNK + 1, 3 * CHUNK + 17] {
            let src = Pieces {
                data: data(n),
                at: 0,
                step: 70_001,
                fail: false,
            };
            let mut r = ThreadedReader::new(src).unwrap();
            let mut out = Vec::new();
            r.read_to_end(&mut out).unwrap();
            assert_eq!(out, data(n), "{n} bytes");
            // Reading past the end stays at the end.
            assert_eq!(r.fill_buf().unwrap().len(), 0);
        }
    }

    #[test]
    fn passes_the_data_before_an_error_then_the_error() {
        let n = 2 * CHUNK + 5;
        let src = Pieces {
            data: data(n),
            at: 0,
            step: 4096,
            fail: true,
        };
        let mut r = ThreadedReader::new(src).unwrap();
        let mut out = vec![0u8; n];
        r.read_exact(&mut out).unwrap();
        assert_eq!(out, data(n));
        let err = r.fill_buf().unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidData);
        assert!(err.to_string().contains("corrupt"));
    }

    #[test]
    fn dropping_early_stops_the_worker() {
        let src = Pieces {
            data: data(20 * CHUNK),
            at: 0,
            step: CHUNK,
            fail: false,
        };
        let mut r = ThreadedReader::new(src).unwrap();
        let mut head = [0u8; 10];
        r.read_exact(&mut head).unwrap();
        assert_eq!(head[..], data(10)[..]);
        drop(r); // Must return although the worker has far more to send.
    }
}
