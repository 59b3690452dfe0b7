//! A 2D grid of pixels, row-major, for the raster algorithms of chapter 5 (`putPixel` /
//! `getPixel`).
use super::{Pixel, PixelRect};

/// `width × height` values of `T`, row-major, rows going down. Access out of bounds returns
/// `None` / `false` instead of panicking.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Canvas<T> {
    width: u32,
    height: u32,
    data: Vec<T>,
}

impl<T: Copy> Canvas<T> {
    /// A canvas filled with `value`.
    pub fn new(width: u32, height: u32, value: T) -> Self {
        Self {
            width,
            height,
            data: vec![value; width as usize * height as usize],
        }
    }

    /// Wraps row-major `data`; `None` unless `data.len() == width·height`.
    pub fn from_vec(width: u32, height: u32, data: Vec<T>) -> Option<Self> {
        (data.len() == width as usize * height as usize).then_some(Self {
            width,
            height,
            data,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn bounds(&self) -> PixelRect {
        PixelRect::of_size(self.width, self.height)
    }

    /// Row-major storage.
    pub fn data(&self) -> &[T] {
        &self.data
    }

    pub fn data_mut(&mut self) -> &mut [T] {
        &mut self.data
    }

    pub fn into_vec(self) -> Vec<T> {
        self.data
    }

    /// Storage index of `(x, y)`, `None` outside.
    pub fn index(&self, x: i32, y: i32) -> Option<usize> {
        let (x, y) = (u32::try_from(x).ok()?, u32::try_from(y).ok()?);
        (x < self.width && y < self.height).then(|| y as usize * self.width as usize + x as usize)
    }

    /// `getPixel`; `None` outside.
    pub fn get(&self, x: i32, y: i32) -> Option<T> {
        self.index(x, y).and_then(|i| self.data.get(i).copied())
    }

    /// `putPixel`; returns false (and does nothing) outside.
    pub fn set(&mut self, x: i32, y: i32, value: T) -> bool {
        match self.index(x, y).and_then(|i| self.data.get_mut(i)) {
            Some(p) => {
                *p = value;
                true
            }
            None => false,
        }
    }

    /// Sets every listed pixel that lies inside; returns how many did.
    pub fn plot_all(&mut self, pixels: impl IntoIterator<Item = Pixel>, value: T) -> usize {
        pixels
            .into_iter()
            .filter(|&(x, y)| self.set(x, y, value))
            .count()
    }

    /// Row `y` as a slice, `None` outside.
    pub fn row(&self, y: i32) -> Option<&[T]> {
        let start = self.index(0, y)?;
        self.data.get(start..start + self.width as usize)
    }

    /// Row `y` as a mutable slice, `None` outside.
    pub fn row_mut(&mut self, y: i32) -> Option<&mut [T]> {
        let start = self.index(0, y)?;
        let w = self.width as usize;
        self.data.get_mut(start..start + w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_bounds_access_is_explicit() {
        let mut c = Canvas::new(3, 2, 0u8);
        assert_eq!(c.get(-1, 0), None);
        assert_eq!(c.get(3, 0), None);
        assert_eq!(c.get(0, 2), None);
        assert!(!c.set(3, 1, 1));
        assert!(c.set(2, 1, 7));
        assert_eq!(c.get(2, 1), Some(7));
        assert_eq!(c.data()[5], 7);
        assert_eq!(c.row(1), Some(&[0u8, 0, 7][..]));
        assert!(c.row(2).is_none());
        assert_eq!(c.plot_all([(0, 0), (5, 5), (1, 1)], 9), 2);
        assert!(Canvas::from_vec(2, 2, vec![0u8; 3]).is_none());
        let empty = Canvas::new(0, 5, 0u8);
        assert_eq!(empty.get(0, 0), None);
        assert!(empty.row(0).is_none());
    }
}
