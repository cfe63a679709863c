#!/usr/bin/env python3
"""Prints the reference vectors of tests/firmware/can/test_sensor_messages.cpp and
test_transfer.cpp, computed by pydronecan (the DroneCAN project's Python implementation, an
implementation independent of windhover's): each message's signature, the CRC seed after the
signature, the payload bytes and the frames of one transfer.

Run: PYTHONPATH=<pydronecan checkout> python3 tests/firmware/can/dronecan_vectors.py
(with the DSDL repository beside it as pydronecan expects, ../DSDL), or after
`pip install dronecan`. The vectors in the tests were printed by pydronecan at commit
08cda37 (github.com/dronecan/pydronecan) with DSDL at commit b4653c7 (github.com/dronecan/DSDL).
Every float in them is exactly representable in the field's format, so no rounding rule is
involved.
"""
import dronecan
from dronecan import uavcan, transport


def show(name, msg, priority, node, tid):
    t = dronecan.TYPENAMES[name]
    tr = transport.Transfer(payload=msg, source_node_id=node, transfer_id=tid,
                            transfer_priority=priority)
    print(f"{name} id={t.default_dtid} signature=0x{t.get_data_type_signature():016X} "
          f"seed=0x{t.base_crc:04X} payload({len(tr.payload)})={tr.payload.hex().upper()}")
    for f in tr.to_frames():
        print(f"  {f.message_id:08X}#{bytes(f.bytes).hex().upper()}")


imu = uavcan.equipment.ahrs.RawIMU()
imu.timestamp.usec = 0x123456789ABC
imu.integration_interval = 0.01
imu.rate_gyro_latest = [0.5, -0.25, 1.0]
imu.rate_gyro_integral = [0.005, -0.0025, 0.01]
imu.accelerometer_latest = [0.125, -2.0, -9.75]
imu.accelerometer_integral = [0.00125, -0.02, -0.0975]
show("uavcan.equipment.ahrs.RawIMU", imu, 16, 42, 3)
imu.covariance = [1.0, 0.5, -0.25]
show("uavcan.equipment.ahrs.RawIMU", imu, 16, 42, 4)

fix = uavcan.equipment.gnss.Fix2()
fix.timestamp.usec = 1000000
fix.gnss_timestamp.usec = 0xABCDEF012345
fix.gnss_time_standard = 3
fix.num_leap_seconds = 18
fix.longitude_deg_1e8 = -12245678901
fix.latitude_deg_1e8 = 4512345678
fix.height_ellipsoid_mm = 123456
fix.height_msl_mm = -7890
fix.ned_velocity = [1.5, -0.25, 0.125]
fix.sats_used = 17
fix.status = 3
fix.mode = 2
fix.sub_mode = 1
fix.covariance = [0.25, 0.5]
fix.pdop = 1.5
show("uavcan.equipment.gnss.Fix2", fix, 16, 42, 31)
ecef = uavcan.equipment.gnss.ECEFPositionVelocity()
ecef.velocity_xyz = [1.0, -2.0, 3.0]
ecef.position_xyz_mm = [4510000000, -30000000000, 34359738367]
ecef.covariance = [2.0]
fix.ecef_position_velocity = [ecef]
show("uavcan.equipment.gnss.Fix2", fix, 16, 42, 0)

baro = uavcan.equipment.air_data.StaticPressure()
baro.static_pressure = 101325.0
baro.static_pressure_variance = 2.5
show("uavcan.equipment.air_data.StaticPressure", baro, 16, 42, 7)

mag = uavcan.equipment.ahrs.MagneticFieldStrength2()
mag.sensor_id = 2
mag.magnetic_field_ga = [0.25, -0.5, 0.375]
show("uavcan.equipment.ahrs.MagneticFieldStrength2", mag, 16, 42, 9)
mag.magnetic_field_covariance = [0.0625, -0.001953125]
show("uavcan.equipment.ahrs.MagneticFieldStrength2", mag, 16, 42, 10)
